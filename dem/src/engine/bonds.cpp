#include "clastic/dem/engine/bonds.hpp"

#include <algorithm>

namespace clastic::dem {

void BondList::add(std::uint32_t a, std::uint32_t b, double ref_distance, double k_n, double k_s,
                   double normal, double shear, std::int32_t grain_id) {
  i.push_back(std::min(a, b));
  j.push_back(std::max(a, b));
  d0.push_back(ref_distance);
  kn.push_back(k_n);
  ks.push_back(k_s);
  normal_strength.push_back(normal);
  shear_strength.push_back(shear);
  us.push_back({});
  alive.push_back(1);
  grain.push_back(grain_id);
}

std::size_t BondList::n_intact() const {
  return std::size_t(std::count(alive.begin(), alive.end(), std::uint8_t(1)));
}

} // namespace clastic::dem
