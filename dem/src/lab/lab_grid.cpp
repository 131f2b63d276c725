// Grains on a regular grid inside the six walls of the box (lab.hpp, GridSampleSpec): a quick,
// deterministic starting state. It is not the paper's preparation (sample preparation is
// `clastic prepare`): the grains are placed apart and the first isotropic stage packs them.
#include "clastic/dem/crush/crush.hpp"
#include "clastic/dem/lab/lab.hpp"

#include <algorithm>

namespace clastic::dem {

Sample grid_sample(const GridSampleSpec& spec, const LabWalls& lw) {
  Sample out;
  System& s = out.system;
  const GrainMaterial& mat = spec.grain.material;
  s.set_contact_law(mat.contact);
  const int n = spec.n[0] * spec.n[1] * spec.n[2];
  std::vector<Grain> grains;
  double D = 0;
  for (int g = 0; g < n; ++g) {
    grains.push_back(build_grain(spec.grain, population_seed(spec.seed, std::size_t(g))));
    D = std::max(D, grains.back().bounding_diameter);
  }
  const double a = spec.spacing * D; // grid spacing
  std::int64_t id = 0;
  for (int g = 0; g < n; ++g) {
    const Grain& gr = grains[std::size_t(g)];
    const int i = g % spec.n[0], j = (g / spec.n[0]) % spec.n[1], k = g / (spec.n[0] * spec.n[1]);
    const Vec3 c{(i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a};
    const auto base = static_cast<std::uint32_t>(s.balls.size());
    for (const Vec3& x : gr.centres)
      s.balls.add(id++, c + x, gr.radius, mat.density, {}, g);
    const BondStrengths bs = draw_bond_strengths(spec.bonds, gr.bonds.size(),
                                                 population_seed(spec.seed, std::size_t(g)));
    // Bonds at zero force in the built state: reference distance d, as in crush_grain().
    for (std::size_t b = 0; b < gr.bonds.size(); ++b)
      s.bonds.add(base + std::uint32_t(gr.bonds[b][0]), base + std::uint32_t(gr.bonds[b][1]),
                  gr.ball_diameter(), mat.bond_kn, mat.bond_ks, bs.normal_strength[b],
                  bs.shear_strength[b], g);
  }
  const Vec3 L{spec.n[0] * a, spec.n[1] * a, spec.n[2] * a};
  // Walls in BoxWall order, normals inward, on the faces of the grid's box.
  s.walls.resize(6);
  for (int ax = 0; ax < 3; ++ax) {
    Wall& lo = s.walls[std::size_t(2 * ax)];
    Wall& hi = s.walls[std::size_t(2 * ax + 1)];
    lo.point = {};
    hi.point = {};
    hi.point[ax] = L[ax];
    lo.normal = {};
    hi.normal = {};
    lo.normal[ax] = 1;
    hi.normal[ax] = -1;
  }
  configure_lab_walls(s, lw);
  s.set_local_damping(spec.damping);
  s.set_time_step_auto(spec.dt_safety);
  s.set_skin(0.1 * spec.grain.ball_diameter);
  s.init();
  out.n_grains = n;
  out.grain_diameter = D;
  out.ball_diameter = spec.grain.ball_diameter;
  out.seed = spec.seed;
  return out;
}

} // namespace clastic::dem
