// Neighbour search: a cell grid with a Verlet skin (Allen & Tildesley 2017, sec. 5.3).
//
// Every pair closer than r_i + r_j + skin at build time is listed once (i < j), with the
// periodic image through which it interacts. The list stays valid until some ball has moved
// half the skin relative to the affinely deforming frame, corrected for box shrinkage (see
// needs_rebuild). The build cost is linear in the number of balls: each ball looks only at the
// 27 cells around its own, cells being at least one cutoff wide.
//
// Layout (for race-free force sums in a fixed order): pairs are sorted by (i, j); the pairs of
// ball b as first member are the range [first[b], first[b+1]). The force pass sums every
// ball's contributions in pair order whatever the number of threads (system.cpp).
#pragma once

#include "clastic/dem/engine/box.hpp"
#include "clastic/dem/engine/particles.hpp"

#include <cstdint>
#include <vector>

namespace clastic::dem {

class StateWriter;
class StateReader;

struct PairList {
  std::vector<std::uint32_t> i, j;
  std::vector<std::uint8_t> image;  ///< image_code of the pair (kNoImage if none)
  std::vector<std::uint32_t> first; ///< size n + 1
  [[nodiscard]] std::size_t size() const { return i.size(); }
};

/// Make room for n elements in v, growing its capacity by half again when it must grow: the
/// per-pair arrays are refilled at every rebuild, and a vector reallocated to the exact size
/// each time the list grows gets fresh pages that fault in on first touch (measured: most of
/// a rebuild's time in phase A of granular20k).
template <class V> void reserve_growing(V& v, std::size_t n) {
  if (n > v.capacity()) v.reserve(n + n / 2);
}

/// A pair to add to a list between builds (a bond that broke: from then on a contact candidate).
struct AddedPair {
  std::uint32_t i, j; ///< i < j
  std::uint8_t image; ///< image code
};

/// Merge `add` (sorted by (i, j), none of them listed) into `p` (sorted by (i, j)) for n balls,
/// in one pass over the list. Returns, for each pair of the new list, the index it had in the
/// old list, or kAddedPair | k for add[k]: the caller moves its aligned per-pair arrays with it.
inline constexpr std::uint32_t kAddedPair = 0x80000000u;
std::vector<std::uint32_t> insert_pairs(PairList& p, std::size_t n,
                                        const std::vector<AddedPair>& add);

class NeighborSearch {
public:
  explicit NeighborSearch(double skin = 0) : skin_(skin) {}
  void set_skin(double skin) { skin_ = skin; }
  [[nodiscard]] double skin() const { return skin_; }
  void set_min_parallel(std::size_t n) { min_parallel_ = n; }

  /// Wrap positions on periodic axes into the box, bin, and list the pairs within reach.
  /// `exclude(i, j)` (i < j) drops a pair from the list (bonded pairs get no contact).
  template <class Exclude>
  void build(Particles& p, const Box& box, PairList& out, Exclude&& exclude);
  void build(Particles& p, const Box& box, PairList& out) {
    build(p, box, out, [](std::uint32_t, std::uint32_t) { return false; });
  }

  /// True when the list may miss a pair now. With displacement delta of the fastest ball
  /// measured in the frame that deforms with the box (scaled to build-time lengths) and s the
  /// smallest ratio L_now / L_build, a pair not listed has distance at least
  /// s (r_c + skin - 2 delta); it must stay above r_c, hence rebuild when
  /// 2 delta >= skin - r_c (1/s - 1). Without deformation this is the usual delta >= skin/2.
  [[nodiscard]] bool needs_rebuild(double max_delta_sq, Vec3 length_now) const;

  /// Displacement of ball b since the build, in the frame scaled with the box.
  [[nodiscard]] Vec3 displacement(const Vec3& x, std::size_t b, Vec3 lo, Vec3 ratio) const {
    const Vec3 d = hadamard(x - lo, ratio) - (x0_[b] - lo);
    return d;
  }
  /// L_build / L_now per axis (1 on open axes), for displacement().
  [[nodiscard]] Vec3 ratio(Vec3 length_now) const;

  [[nodiscard]] long n_builds() const { return n_builds_; }
  /// Checkpoint of what needs_rebuild() and displacement() read (checkpoint_state.cpp).
  void save_state(StateWriter& out) const;
  void load_state(StateReader& in);
  [[nodiscard]] Vec3 grid() const { return {double(nc_[0]), double(nc_[1]), double(nc_[2])}; }

private:
  double skin_;
  double rc_max_ = 0; ///< largest r_i + r_j
  std::size_t min_parallel_ = 2048;
  long n_builds_ = 0;
  std::vector<Vec3> x0_;
  Vec3 l0_{1, 1, 1};
  std::array<bool, 3> periodic_{};
  int nc_[3] = {1, 1, 1};
  std::vector<std::uint32_t> cell_start_, cell_balls_, cell_of_;
  std::vector<std::uint32_t> count_;
  // Per thread: the pairs of its balls (j, image code) in ball order, from the one visit of a
  // build, copied into the list once every thread's count is known.
  struct alignas(64) Found { // one cache line per thread: the vectors grow at every push
    std::vector<std::uint32_t> j;
    std::vector<std::uint8_t> image;
  };
  std::vector<Found> found_;

  void bin(Particles& p, const Box& box, Vec3& lo, Vec3& cs);
};

} // namespace clastic::dem

#include "clastic/dem/engine/neighbor_impl.hpp"
