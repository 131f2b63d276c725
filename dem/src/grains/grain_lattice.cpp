// Lattice spheres and touching pairs (grain.hpp). Sites are enumerated from integer indices so
// that the order, and hence the ball numbering of every grain, is the same on every platform.
#include "clastic/dem/grains/grain.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

namespace clastic::dem {

namespace {

// Relative tolerance for "on the cutoff sphere" and "touching": lattice coordinates carry
// rounding of a few ulp (sqrt(3), sqrt(8/3)), far below 1e-9, and distinct lattice distances
// differ by much more (the closest shells of the lattices here differ by > 1 %).
constexpr double rel_tol = 1e-9;

struct Site {
  Eigen::Vector3d x; // in units of d
  long long r2_key;  // |x|^2 in units of 1e-6 d^2, for a platform-independent shell order
  std::tuple<int, int, int> ijk;
};

// Site of index (i, j, k) in units of d.
Eigen::Vector3d hcp_site(int i, int j, int k) {
  // a1 = (1, 0, 0), a2 = (1/2, sqrt(3)/2, 0), layer spacing h = sqrt(2/3) (c = 2h =
  // sqrt(8/3)). The central site is an A site; odd layers are B, shifted by (a1 + a2) / 3, so
  // that the stacking is ...BAB... about the centre (HCP; ABC would be FCC).
  const double s = (k % 2 != 0) ? 1.0 / 3.0 : 0.0;
  const double a = i + s, b = j + s;
  return {a + 0.5 * b, std::sqrt(3.0) / 2.0 * b, std::sqrt(2.0 / 3.0) * k};
}

} // namespace

const char* lattice_name(Lattice l) {
  switch (l) {
  case Lattice::Hcp:
    return "hcp";
  case Lattice::SimpleCubic:
    return "sc";
  case Lattice::Fcc:
    return "fcc";
  }
  return "?";
}

std::vector<Vec3> lattice_sphere(Lattice lattice, double d, double cutoff_ratio) {
  const double rc2 = cutoff_ratio * cutoff_ratio * (1.0 + rel_tol);
  // Index range: generous enough for the oblique HCP basis (|i|, |j| up to about 1.2 r / d).
  const int n = static_cast<int>(std::ceil(2.0 * cutoff_ratio)) + 2;
  std::vector<Site> sites;
  for (int k = -n; k <= n; ++k)
    for (int j = -n; j <= n; ++j)
      for (int i = -n; i <= n; ++i) {
        Eigen::Vector3d x;
        switch (lattice) {
        case Lattice::Hcp:
          x = hcp_site(i, j, k);
          break;
        case Lattice::SimpleCubic:
          x = Eigen::Vector3d(i, j, k);
          break;
        case Lattice::Fcc:
          // Cubic cell of side sqrt(2) d: sites (i, j, k) d / sqrt(2) with i + j + k even;
          // nearest neighbours at (1, 1, 0) d / sqrt(2), distance d.
          if ((i + j + k) % 2 != 0) continue;
          x = Eigen::Vector3d(i, j, k) / std::sqrt(2.0);
          break;
        }
        const double r2 = x.squaredNorm();
        if (r2 > rc2) continue;
        sites.push_back({x, std::llround(r2 * 1e6), {k, j, i}});
      }
  std::sort(sites.begin(), sites.end(), [](const Site& a, const Site& b) {
    return std::tie(a.r2_key, a.ijk) < std::tie(b.r2_key, b.ijk);
  });
  std::vector<Vec3> out;
  out.reserve(sites.size());
  for (const auto& s : sites)
    out.push_back({s.x.x() * d, s.x.y() * d, s.x.z() * d});
  return out;
}

std::vector<Bond> touching_pairs(const std::vector<Vec3>& centres, double d) {
  // O(n^2) is right for grains of tens to a few thousand balls, and built once per grain.
  std::vector<Bond> bonds;
  const auto n = static_cast<std::int32_t>(centres.size());
  for (std::int32_t i = 0; i < n; ++i)
    for (std::int32_t j = i + 1; j < n; ++j)
      if (std::abs(norm(centres[i] - centres[j]) - d) <= rel_tol * d) bonds.push_back({i, j});
  return bonds;
}

} // namespace clastic::dem
