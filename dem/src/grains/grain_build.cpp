// Building one grain: lattice sphere, random omission (kept connected), centring, rotation.
#include "clastic/dem/grains/grain.hpp"

#include "clastic/core/error.hpp"
#include "clastic/dem/engine/random.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace clastic::dem {

namespace {

constexpr int max_omission_draws = 1000;

bool one_piece(std::size_t n, const std::vector<Bond>& bonds) {
  const auto label = connected_pieces(n, bonds, {});
  return std::all_of(label.begin(), label.end(), [](std::int32_t l) { return l == 0; });
}

Eigen::Matrix3d draw_rotation(Orientation o, std::uint64_t seed) {
  Rng rng(seed, GrainStream::Orientation);
  switch (o) {
  case Orientation::Random:
    return rng.rotation();
  case Orientation::Axial: {
    const double t = 2.0 * std::numbers::pi * rng.uniform();
    Eigen::Matrix3d r;
    r << std::cos(t), -std::sin(t), 0, std::sin(t), std::cos(t), 0, 0, 0, 1;
    return r;
  }
  case Orientation::Fixed:
    break;
  }
  return Eigen::Matrix3d::Identity();
}

} // namespace

Grain build_grain(const GrainSpec& spec, std::uint64_t seed) {
  const double d = spec.ball_diameter;
  const auto sites = lattice_sphere(spec.lattice, d, spec.cutoff_ratio);
  const auto all_bonds = touching_pairs(sites, d);
  const auto n_sites = sites.size();
  if (n_sites < 2)
    throw NumericalError(fmt::format("a grain needs at least 2 balls: the {} sphere of cutoff "
                                     "{} d holds {}",
                                     lattice_name(spec.lattice), spec.cutoff_ratio, n_sites));

  // Omission: exactly round(fraction * n) balls, uniformly without replacement (partial
  // Fisher-Yates on the site list), redrawn while the rest is not one bonded piece. This draws
  // from the omission patterns conditioned on connectivity, which is what a grain is.
  const auto n_omit = static_cast<std::size_t>(std::llround(spec.omit_fraction * double(n_sites)));
  if (n_omit + 2 > n_sites)
    throw NumericalError(
        fmt::format("omitting {} of {} balls leaves fewer than 2", n_omit, n_sites));
  std::vector<std::int32_t> keep(n_sites);
  for (std::size_t i = 0; i < n_sites; ++i)
    keep[i] = static_cast<std::int32_t>(i);
  std::vector<Bond> bonds = all_bonds;
  if (n_omit > 0) {
    Rng rng(seed, GrainStream::Omission);
    bool found = false;
    for (int draw = 0; draw < max_omission_draws && !found; ++draw) {
      std::vector<std::int32_t> order(n_sites);
      for (std::size_t i = 0; i < n_sites; ++i)
        order[i] = static_cast<std::int32_t>(i);
      for (std::size_t i = 0; i < n_omit; ++i)
        std::swap(order[i], order[i + rng.index(n_sites - i)]);
      std::vector<std::uint8_t> omitted(n_sites, 0);
      for (std::size_t i = 0; i < n_omit; ++i)
        omitted[static_cast<std::size_t>(order[i])] = 1;
      // Renumber the kept sites in site order, and keep the bonds between kept sites.
      std::vector<std::int32_t> new_index(n_sites, -1);
      keep.clear();
      for (std::size_t i = 0; i < n_sites; ++i)
        if (!omitted[i]) {
          new_index[i] = static_cast<std::int32_t>(keep.size());
          keep.push_back(static_cast<std::int32_t>(i));
        }
      bonds.clear();
      for (const auto& b : all_bonds) {
        const auto i = new_index[static_cast<std::size_t>(b[0])];
        const auto j = new_index[static_cast<std::size_t>(b[1])];
        if (i >= 0 && j >= 0) bonds.push_back({i, j});
      }
      found = one_piece(keep.size(), bonds);
    }
    if (!found)
      throw NumericalError(fmt::format(
          "omitting {} of {} balls ({} lattice, cutoff {} d) split the grain in each of {} "
          "draws: lower grain.omit_fraction",
          n_omit, n_sites, lattice_name(spec.lattice), spec.cutoff_ratio, max_omission_draws));
  }

  Grain g;
  g.radius = 0.5 * d;
  g.n_sites = static_cast<std::int32_t>(n_sites);
  g.site = keep;
  g.bonds = std::move(bonds);
  g.rotation = draw_rotation(spec.orientation, seed);
  // Grain centre = centroid of the balls (the centre of mass for equal balls). Without
  // omission the lattice spheres here are symmetric about the central site (HCP: mirror in the
  // basal plane and threefold about c), so the centre is the central ball.
  Vec3 c{};
  for (auto i : keep)
    c += sites[static_cast<std::size_t>(i)];
  c = (1.0 / double(keep.size())) * c;
  double r_max = 0;
  g.centres.reserve(keep.size());
  for (auto i : keep) {
    const Vec3 y = sites[static_cast<std::size_t>(i)] - c;
    const Eigen::Vector3d x = g.rotation * Eigen::Vector3d(y.x, y.y, y.z);
    r_max = std::max(r_max, x.norm());
    g.centres.push_back({x.x(), x.y(), x.z()});
  }
  // Bounding sphere about the centroid (not the minimal enclosing sphere, which differs only
  // once balls are omitted): D = 2 (max |x_i| + d/2); HCP-57: 2 (2d + d/2) = 5d.
  g.bounding_diameter = 2.0 * (r_max + g.radius);
  return g;
}

} // namespace clastic::dem
