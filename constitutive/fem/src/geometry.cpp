// Meshes of `clastic fem` and the names of their faces. The coarse mesh is built serially on
// every rank (the same on all: deterministic distortion seed), then handed to p4est and refined
// globally, so that a run on N ranks has exactly the mesh of a run on one.
#include "solver.hpp"

#include "clastic/core/error.hpp"

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria.h>

#include <fmt/format.h>

#include <cmath>
#include <functional>

namespace clastic::fem {

using namespace dealii;

namespace {

/// Cell sizes over [0, length]: n1 uniform cells of size h over [0, a], then n2 cells growing
/// geometrically from h to fill [a, length] (uniform when that is no coarser). Used by the
/// footing so that the footing edge x = B/2 is a mesh line and cells grow away from it.
std::vector<double> graded(double a, int n1, double length, int n2) {
  std::vector<double> s(n1, a / n1);
  const double h = a / n1, rest = length - a;
  if (n2 <= 0) return s;
  if (rest / n2 <= h) {
    s.insert(s.end(), n2, rest / n2);
    return s;
  }
  // h (r^n2 - 1) / (r - 1) = rest, solved for r > 1 by bisection.
  double lo = 1 + 1e-12, hi = 2;
  const auto sum = [&](double r) { return h * (std::pow(r, n2) - 1) / (r - 1); };
  while (sum(hi) < rest)
    hi *= 2;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (sum(mid) < rest ? lo : hi) = mid;
  }
  const double r = 0.5 * (lo + hi);
  double x = h;
  for (int i = 0; i < n2; ++i, x *= r)
    s.push_back(x);
  // Remove the round-off so that the last vertex is exactly at `length`.
  double total = 0;
  for (double v : s)
    total += v;
  s.back() += length - total;
  return s;
}

template <int dim>
bool all_vertices(const typename Triangulation<dim>::face_iterator& f,
                  const std::function<bool(const Point<dim>&)>& pred) {
  for (unsigned v = 0; v < f->n_vertices(); ++v)
    if (!pred(f->vertex(v))) return false;
  return true;
}

} // namespace

template <int dim>
void make_mesh(const MeshConfig& cfg, parallel::distributed::Triangulation<dim>& tria,
               std::map<std::string, FaceInfo>& faces) {
  Triangulation<dim> coarse;
  const int top_axis = dim - 1; // vertical axis: y in 2-D, z in 3-D
  Point<dim> extent;
  for (int d = 0; d < dim; ++d)
    extent[d] = cfg.size[d];
  const double tol = 1e-9 * (cfg.shape == Shape::QuarterRing ? cfg.outer_radius : extent.norm());
  faces.clear();
  const char* axis = "xyz";

  if (cfg.shape == Shape::QuarterRing) {
    GridGenerator::quarter_hyper_shell(coarse, Point<dim>(), cfg.inner_radius, cfg.outer_radius,
                                       static_cast<unsigned>(cfg.ring_cells), false);
    faces["inner"] = {10, -1, 0};
    faces["outer"] = {11, -1, 0};
    for (int d = 0; d < dim; ++d)
      faces[fmt::format("{}0", axis[d])] = {types::boundary_id(2 * d), d, -1};
  } else {
    std::vector<std::vector<double>> steps(dim);
    for (int d = 0; d < dim; ++d) {
      const int n = cfg.cells[d];
      const bool footing_axis = cfg.shape == Shape::Footing && d < dim - 1;
      if (footing_axis) {
        const int n1 = std::max(1, n / 4);
        steps[d] = graded(cfg.footing_half_width, n1, cfg.size[d], n - n1);
      } else if (cfg.shape == Shape::Footing) {
        // Vertical: fine under the footing (the top), growing with depth.
        const double h_top = cfg.footing_half_width / std::max(1, cfg.cells[0] / 4);
        auto s = graded(std::min(h_top, cfg.size[d] / n), 1, cfg.size[d], n - 1);
        steps[d].assign(s.rbegin(), s.rend());
      } else {
        steps[d].assign(n, cfg.size[d] / n);
      }
    }
    GridGenerator::subdivided_hyper_rectangle(coarse, steps, Point<dim>(), extent, false);
    if (cfg.distortion > 0) GridTools::distort_random(cfg.distortion, coarse, true, cfg.seed);
    for (int d = 0; d < dim; ++d) {
      faces[fmt::format("{}0", axis[d])] = {types::boundary_id(2 * d), d, -1};
      faces[fmt::format("{}1", axis[d])] = {types::boundary_id(2 * d + 1), d, +1};
    }
    if (cfg.shape == Shape::Footing) {
      faces.erase(fmt::format("{}1", axis[top_axis]));
      faces["footing"] = {20, top_axis, +1};
      faces["surface"] = {21, top_axis, +1};
    }
  }

  // Boundary ids from the geometry: a face belongs to a named face when all its vertices do.
  for (const auto& cell : coarse.active_cell_iterators())
    for (const auto f : cell->face_indices()) {
      const auto face = cell->face(f);
      if (!face->at_boundary()) continue;
      bool found = false;
      for (const auto& [name, info] : faces) {
        std::function<bool(const Point<dim>&)> on;
        if (name == "inner" || name == "outer") {
          const double r = name == "inner" ? cfg.inner_radius : cfg.outer_radius;
          on = [&, r](const Point<dim>& p) { return std::abs(p.norm() - r) < tol; };
        } else if (name == "footing") {
          // The footing: top vertices within the loaded strip (square in 3-D). "footing"
          // sorts before "surface" in the map, so the rest of the top becomes "surface".
          on = [&](const Point<dim>& p) {
            if (std::abs(p[top_axis] - extent[top_axis]) > tol) return false;
            for (int d = 0; d < dim - 1; ++d)
              if (p[d] > cfg.footing_half_width + tol) return false;
            return true;
          };
        } else if (name == "surface") {
          on = [&](const Point<dim>& p) { return std::abs(p[top_axis] - extent[top_axis]) < tol; };
        } else {
          const int d = info.normal_axis;
          const double x = info.normal_sign > 0 ? extent[d] : 0.0;
          on = [&, d, x](const Point<dim>& p) { return std::abs(p[d] - x) < tol; };
        }
        if (all_vertices<dim>(face, on)) {
          face->set_boundary_id(info.id);
          found = true;
          break;
        }
      }
      if (!found)
        throw NumericalError(fmt::format("mesh: a boundary face at ({}, {}) matches no named "
                                         "face",
                                         face->center()[0], face->center()[1]));
    }

  tria.copy_triangulation(coarse);
  tria.refine_global(static_cast<unsigned>(cfg.refinements));
}

template void make_mesh<2>(const MeshConfig&, parallel::distributed::Triangulation<2>&,
                           std::map<std::string, FaceInfo>&);
template void make_mesh<3>(const MeshConfig&, parallel::distributed::Triangulation<3>&,
                           std::map<std::string, FaceInfo>&);

} // namespace clastic::fem
