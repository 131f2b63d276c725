// Binary serialisation for checkpoints: raw bytes of trivially copyable values and vectors of
// them, in a fixed order, so that a restored System is bitwise the one that was saved (doubles
// are copied, never printed and parsed: LAMMPS users lost bond reference states in text
// restarts; docs/architecture.md, "Restarts are exact"). The layout is that of the machine
// that wrote it (same build).
// Integrity: every file ends with the 64-bit FNV-1a hash of all bytes before it (Fowler, Noll
// and Vo; IETF draft-eastlake-fnv), little-endian; a reader verifies it before parsing, so a
// flipped byte anywhere is an IoError naming the file (docs/input-checks.md).
#pragma once

#include "clastic/core/error.hpp"

#include <fmt/format.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace clastic::dem {

/// FNV-1a, 64 bits: offset basis 14695981039346656037, prime 1099511628211.
inline std::uint64_t fnv1a64(std::string_view s) {
  std::uint64_t h = 14695981039346656037ull;
  for (const unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

/// `content` followed by its FNV-1a 64 hash (8 bytes, little-endian).
inline std::string sealed(const std::string& content) {
  std::string out;
  out.reserve(content.size() + 8);
  out = content;
  const std::uint64_t h = fnv1a64(content);
  for (int k = 0; k < 8; ++k)
    out.push_back(char((h >> (8 * k)) & 0xffu));
  return out;
}

/// Check and remove the hash that sealed() appended; IoError naming `path` and `what` (e.g.
/// "checkpoint") when it is missing or does not match. `version_hint` is added to the message
/// (a file of an older format, written without the hash, fails here too).
inline void unseal(std::string& bytes, const std::string& path, const std::string& what,
                   const std::string& version_hint = "") {
  if (bytes.size() < 8)
    throw IoError(fmt::format("{}: {} corrupt (shorter than its checksum)", path, what));
  const std::size_t n = bytes.size() - 8;
  std::uint64_t stored = 0;
  for (int k = 0; k < 8; ++k)
    stored |= std::uint64_t(static_cast<unsigned char>(bytes[n + std::size_t(k)])) << (8 * k);
  const std::uint64_t actual = fnv1a64(std::string_view(bytes.data(), n));
  if (stored != actual)
    throw IoError(fmt::format("{}: {} corrupt (FNV-1a 64 checksum {:016x}, content hashes to "
                              "{:016x}: truncated, altered or damaged){}",
                              path, what, stored, actual, version_hint));
  bytes.resize(n);
}

/// For unseal()'s message: the version field that follows the magic string (of `magic_len`
/// characters, preceded by its 64-bit length) when it differs from `current`.
inline std::string version_hint(const std::string& bytes, std::size_t magic_len,
                                std::uint32_t current) {
  std::uint32_t v = 0;
  const std::size_t at = sizeof(std::uint64_t) + magic_len;
  if (bytes.size() < at + sizeof v) return "";
  std::memcpy(&v, bytes.data() + at, sizeof v);
  if (v == current) return "";
  return fmt::format("; its version field reads {}, this build reads {} (a file of another "
                     "build?)",
                     v, current);
}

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
    for (const auto& e : v)
      put(e);
  }
  [[nodiscard]] const std::string& bytes() const { return buf_; }
  /// The bytes with their checksum, as written to disk.
  [[nodiscard]] std::string sealed_bytes() const { return sealed(buf_); }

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
    for (auto& e : v)
      get(e);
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
