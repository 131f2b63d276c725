// A crushing run as bytes, for the exchange between MPI ranks (crush.hpp). Every field is a
// plain number or a vector of trivially copyable values, so the bytes are the values
// themselves: a run sent to another rank is bitwise the run computed here.
#include "clastic/core/error.hpp"
#include "clastic/dem/crush/crush.hpp"

#include <cstring>
#include <type_traits>

namespace clastic::dem {

namespace {

struct Packer {
  std::string out;
  template <class T> void put(const T& x) {
    static_assert(std::is_trivially_copyable_v<T>);
    out.append(reinterpret_cast<const char*>(&x), sizeof(T));
  }
  template <class T> void put(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    put(static_cast<std::uint64_t>(v.size()));
    out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
};

struct Unpacker {
  const std::string& in;
  std::size_t pos = 0;
  void need(std::size_t n) const {
    if (pos + n > in.size())
      throw Error("unpack_crush_run: the bytes end before the run does (" +
                  std::to_string(in.size()) + " bytes)");
  }
  template <class T> void get(T& x) {
    static_assert(std::is_trivially_copyable_v<T>);
    need(sizeof(T));
    std::memcpy(static_cast<void*>(&x), in.data() + pos, sizeof(T));
    pos += sizeof(T);
  }
  template <class T> void get(std::vector<T>& v) {
    std::uint64_t n = 0;
    get(n);
    // A count the bytes cannot hold is refused before n * sizeof(T) can wrap around.
    if (n > (in.size() - pos) / sizeof(T)) need(in.size() - pos + 1);
    v.resize(n);
    // An empty vector's data() may be null: memcpy with a null pointer is undefined even for
    // 0 bytes (C17 7.24.1; UndefinedBehaviorSanitizer on app.crush_mpi_one_vs_two_ranks).
    if (n) std::memcpy(static_cast<void*>(v.data()), in.data() + pos, n * sizeof(T));
    pos += n * sizeof(T);
  }
};

// One list of the fields, in one order, for both directions.
template <class IO, class Run> void fields(IO& io, Run& r) {
  io.put_or_get(r.outcome);
  io.put_or_get(r.curve.displacement);
  io.put_or_get(r.curve.force);
  io.put_or_get(r.curve.force_upper);
  io.put_or_get(r.curve.force_lower);
  io.put_or_get(r.curve.bonds_broken);
  io.put_or_get(r.breaks);
  io.put_or_get(r.fragment_sizes);
  io.put_or_get(r.steps);
  io.put_or_get(r.dt);
  io.put_or_get(r.n_balls);
  io.put_or_get(r.n_bonds);
  io.put_or_get(r.bounding_diameter);
}

struct Put : Packer {
  template <class T> void put_or_get(const T& x) { put(x); }
};
struct Get : Unpacker {
  template <class T> void put_or_get(T& x) { get(x); }
};

} // namespace

std::string pack_crush_run(const CrushRun& run) {
  Put p;
  fields(p, run);
  return std::move(p.out);
}

CrushRun unpack_crush_run(const std::string& bytes) {
  CrushRun r;
  Get g{{bytes}};
  fields(g, r);
  if (g.pos != bytes.size())
    throw Error("unpack_crush_run: " + std::to_string(bytes.size() - g.pos) +
                " bytes left after the run");
  return r;
}

} // namespace clastic::dem
