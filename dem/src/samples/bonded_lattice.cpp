// Building the bonded lattice scene (bonded_lattice.hpp).
#include "clastic/dem/samples/bonded_lattice.hpp"

#include "clastic/core/error.hpp"
#include "clastic/dem/crush/crush.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace clastic::dem {

double bonded_lattice_critical_dt(double mass, double k_max) {
  return std::sqrt(0.4 * mass / (12.0 * k_max));
}

BondedLattice build_bonded_lattice(const BondedLatticeSpec& spec, System& s) {
  for (int a = 0; a < 3; ++a)
    if (spec.n_grains[a] < 1)
      throw NumericalError(fmt::format("bonded lattice: {} grains along {}: need at least 1",
                                       spec.n_grains[a], "xyz"[a]));
  if (!(spec.spacing_ratio >= 1.0))
    throw NumericalError(fmt::format("bonded lattice: spacing_ratio = {:g}: must be >= 1 (below "
                                     "it grains of random orientation may overlap)",
                                     spec.spacing_ratio));
  if (!(spec.density > 0) || !(spec.kn > 0) || !(spec.bond_kn > 0) || !(spec.bond_ks > 0))
    throw NumericalError("bonded lattice: density, kn, bond_kn and bond_ks must be > 0");
  if (!(spec.dt_safety > 0 && spec.dt_safety <= 1))
    throw NumericalError(
        fmt::format("bonded lattice: dt_safety = {:g}: must be in (0, 1]", spec.dt_safety));

  const int nx = spec.n_grains[0], ny = spec.n_grains[1], nz = spec.n_grains[2];
  const std::size_t n_grains = std::size_t(nx) * std::size_t(ny) * std::size_t(nz);

  s = System{};
  BondedLattice out;
  out.n_grains = n_grains;
  // Build every grain first: the spacing must bound the largest of them (omission moves the
  // centroid, so an omitted grain's bounding sphere about it can exceed the full one's).
  std::vector<Grain> grains;
  grains.reserve(n_grains);
  for (std::size_t g = 0; g < n_grains; ++g) {
    grains.push_back(build_grain(spec.grain, population_seed(spec.seed, g)));
    out.grain_diameter = std::max(out.grain_diameter, grains.back().bounding_diameter);
  }
  out.spacing = spec.spacing_ratio * out.grain_diameter;
  s.box.lo = {0, 0, 0};
  s.box.hi = {nx * out.spacing, ny * out.spacing, nz * out.spacing};
  s.box.periodic = {true, true, true};
  for (std::size_t g = 0; g < n_grains; ++g) {
    const std::uint64_t seed = population_seed(spec.seed, g);
    const Grain& grain = grains[g];
    const int gx = int(g % std::size_t(nx)), gy = int((g / std::size_t(nx)) % std::size_t(ny)),
              gz = int(g / (std::size_t(nx) * std::size_t(ny)));
    const Vec3 centre{(gx + 0.5) * out.spacing, (gy + 0.5) * out.spacing, (gz + 0.5) * out.spacing};
    const auto base = static_cast<std::uint32_t>(s.balls.size());
    const auto n_local = grain.n_balls();
    for (std::size_t b = 0; b < n_local; ++b)
      s.balls.add(std::int64_t(base + b), centre + grain.centres[b], grain.radius, spec.density, {},
                  std::int32_t(g));
    const BondStrengths st = draw_bond_strengths(spec.strength, grain.bonds.size(), seed);
    for (std::size_t k = 0; k < grain.bonds.size(); ++k) {
      const auto i = base + std::uint32_t(grain.bonds[k][0]);
      const auto j = base + std::uint32_t(grain.bonds[k][1]);
      // Reference distance = the built distance (d up to rounding): zero force at rest.
      const double d0 = norm(s.balls.x[i] - s.balls.x[j]);
      s.bonds.add(i, j, d0, spec.bond_kn, spec.bond_ks, st.normal_strength[k], st.shear_strength[k],
                  std::int32_t(g));
      out.n_flawed += st.flawed[k];
    }
  }
  out.n_balls = s.balls.size();
  out.n_bonds = s.bonds.size();

  s.set_contact_law({spec.kn, spec.ks, 0.0, 0.0, spec.friction});
  s.set_local_damping(spec.local_damping);
  const double d = spec.grain.ball_diameter;
  const double mass = spec.density * std::numbers::pi / 6.0 * d * d * d;
  const double k_max = std::max({spec.kn, spec.ks, spec.bond_kn, spec.bond_ks});
  out.dt = spec.dt_safety * bonded_lattice_critical_dt(mass, k_max);
  s.set_time_step(out.dt);
  s.set_skin(spec.skin_ratio * d);
  return out;
}

void start_rigid_grains(System& s, Vec3 box_velocity) {
  s.set_box_velocity(box_velocity);
  const Vec3 len = s.box.length();
  const Vec3 rate{box_velocity.x / len.x, box_velocity.y / len.y, box_velocity.z / len.z};
  // Centroids of the grains (grain ids 0 .. G-1 from build_bonded_lattice; free balls skipped).
  std::int32_t n_grains = 0;
  for (const auto g : s.balls.grain)
    n_grains = std::max(n_grains, g + 1);
  std::vector<Vec3> centre(static_cast<std::size_t>(n_grains));
  std::vector<double> count(static_cast<std::size_t>(n_grains), 0.0);
  for (std::size_t b = 0; b < s.balls.size(); ++b) {
    const auto g = s.balls.grain[b];
    if (g < 0) continue;
    centre[std::size_t(g)] += s.balls.x[b];
    count[std::size_t(g)] += 1;
  }
  for (std::size_t g = 0; g < centre.size(); ++g)
    if (count[g] > 0) centre[g] = (1.0 / count[g]) * centre[g];
  for (std::size_t b = 0; b < s.balls.size(); ++b) {
    const auto g = s.balls.grain[b];
    if (g < 0) continue;
    s.balls.v[b] = -hadamard(rate, s.balls.x[b] - centre[std::size_t(g)]);
    // One step back along it: the force pass comes after the drift and before the step's
    // remap, so it then sees the grain at its built shape (bond lengths d0) every step.
    s.balls.x[b] -= s.dt() * s.balls.v[b];
  }
}

std::array<int, 3> lattice_for_balls(double target_balls, std::size_t balls_per_grain) {
  const double g = std::max(1.0, target_balls / double(std::max<std::size_t>(balls_per_grain, 1)));
  std::array<int, 3> best{1, 1, 1};
  double best_diff = std::numeric_limits<double>::infinity();
  long best_prod = 1;
  const int top = int(std::ceil(std::cbrt(g))) + 1;
  for (int a = 1; a <= top; ++a) {
    const int zmax = std::max(a + 1, int(std::floor(1.25 * a)));
    for (int b = a; b <= zmax; ++b)
      for (int c = b; c <= zmax; ++c) {
        const long prod = long(a) * b * c;
        const double diff = std::abs(double(prod) - g);
        if (diff < best_diff || (diff == best_diff && prod < best_prod)) {
          best = {a, b, c};
          best_diff = diff;
          best_prod = prod;
        }
      }
  }
  return best;
}

} // namespace clastic::dem
