// Binary serialisation for checkpoints: raw bytes of trivially copyable values and vectors of
// them, in a fixed order, so that a restored System is bitwise the one that was saved (doubles
// are copied, never printed and parsed: LAMMPS users lost bond reference states in text
// restarts, lessons.md). The layout is that of the machine that wrote it (same build).
#pragma once

#include "clastic/core/error.hpp"

#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

namespace clastic::dem {

class StateWriter {
public:
  template <class T> void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const char*>(&v);
    buf_.append(p, sizeof(T));
  }
  template <class T> void put(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    put(std::uint64_t(v.size()));
    buf_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void put(const std::string& s) {
    put(std::uint64_t(s.size()));
    buf_.append(s);
  }
  template <class T> void put(const std::vector<std::vector<T>>& v) {
    put(std::uint64_t(v.size()));
    for (const auto& e : v) put(e);
  }
  [[nodiscard]] const std::string& bytes() const { return buf_; }

private:
  std::string buf_;
};

class StateReader {
public:
  StateReader(const std::string& bytes, std::string name) : buf_(bytes), name_(std::move(name)) {}
  template <class T> void get(T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    need(sizeof(T));
    std::memcpy(&v, buf_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
  }
  template <class T> void get(std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const std::uint64_t n = count(sizeof(T));
    v.resize(n);
    if (n) std::memcpy(v.data(), buf_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
  }
  void get(std::string& s) {
    const std::uint64_t n = count(1);
    s.assign(buf_.data() + pos_, n);
    pos_ += n;
  }
  template <class T> void get(std::vector<std::vector<T>>& v) {
    const std::uint64_t n = count(sizeof(std::uint64_t));
    v.resize(n);
    for (auto& e : v) get(e);
  }
  [[nodiscard]] bool done() const { return pos_ == buf_.size(); }
  [[nodiscard]] const std::string& name() const { return name_; }

private:
  const std::string& buf_;
  std::string name_;
  std::size_t pos_ = 0;
  void need(std::size_t n) const {
    if (buf_.size() - pos_ < n)
      throw IoError(name_ + ": checkpoint truncated or corrupt (read past its end)");
  }
  std::uint64_t count(std::size_t elem) {
    std::uint64_t n = 0;
    get(n);
    if (elem && n > (buf_.size() - pos_) / elem)
      throw IoError(name_ + ": checkpoint corrupt (a length exceeds the file)");
    return n;
  }
};

} // namespace clastic::dem
