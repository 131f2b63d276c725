// Connected pieces of a bonded set of balls: a grain must be one piece when built, and after a
// crushing test its pieces are the fragments (grain.hpp).
#include "clastic/dem/grains/grain.hpp"

#include <numeric>

namespace clastic::dem {

std::vector<std::int32_t> connected_pieces(std::size_t n_balls, const std::vector<Bond>& bonds,
                                           const std::vector<std::uint8_t>& alive) {
  // Union-find with path halving; the root of a set is always its smallest ball index, so the
  // numbering below does not depend on the bond order.
  std::vector<std::int32_t> parent(n_balls);
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&](std::int32_t i) {
    while (parent[i] != i) {
      parent[i] = parent[parent[i]];
      i = parent[i];
    }
    return i;
  };
  for (std::size_t b = 0; b < bonds.size(); ++b) {
    if (!alive.empty() && alive[b] == 0) continue;
    const std::int32_t ri = find(bonds[b][0]), rj = find(bonds[b][1]);
    if (ri < rj)
      parent[rj] = ri;
    else if (rj < ri)
      parent[ri] = rj;
  }
  std::vector<std::int32_t> label(n_balls, -1), piece_of_root(n_balls, -1);
  std::int32_t n_pieces = 0;
  for (std::size_t i = 0; i < n_balls; ++i) {
    const auto r = static_cast<std::size_t>(find(static_cast<std::int32_t>(i)));
    if (piece_of_root[r] < 0) piece_of_root[r] = n_pieces++;
    label[i] = piece_of_root[r];
  }
  return label;
}

} // namespace clastic::dem
