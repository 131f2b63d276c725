// What a `clastic fem` run is asked to do, as plain data (no deal.II): read from the input
// file by fem_params.cpp against the declared tables, consumed by the solver.
//
// Conventions: SI units; stresses, strains and pressures compression positive (as in the
// constitutive module); displacements are ordinary vectors along x, y (, z). In 2-D the
// problem is plane strain in the x-y plane (eps_zz = eps_xz = eps_yz = 0), or axisymmetric
// about the y axis (x = r, y = z; Voigt xx = rr, yy = zz, zz = hoop theta-theta, xy = rz).
#pragma once

#include "clastic/constitutive/model.hpp"
#include "clastic/core/error.hpp"

#include <array>
#include <string>
#include <vector>

namespace clastic::fem {

enum class Shape {
  Box,         ///< [0, Lx] x [0, Ly] (x [0, Lz]); faces x0 x1 y0 y1 (z0 z1)
  QuarterRing, ///< quarter annulus (2-D) or eighth of a spherical shell (3-D) at the origin;
               ///< faces inner, outer, x0, y0 (, z0): the Lame problems
  Footing,     ///< Box whose top face is split at x = footing_half_width (and y, in 3-D) into
               ///< faces footing and surface; the other faces as for Box (top is y1 in 2-D, z1)
};

struct MeshConfig {
  int dim = 3;
  int degree = 1; ///< Q1 or Q2 (Lagrange, on a mapping of the same degree)
  Shape shape = Shape::Box;
  std::array<double, 3> size{1, 1, 1};           ///< Box / Footing extents [m]
  std::array<int, 3> cells{1, 1, 1};             ///< Box / Footing initial subdivisions
  double inner_radius = 0.1, outer_radius = 0.2; ///< QuarterRing [m]
  int ring_cells = 0;    ///< QuarterRing: initial cells around (0: deal.II's choice)
  int refinements = 0;   ///< global refinements of the initial mesh
  double distortion = 0; ///< interior vertices moved at random by this fraction of the cell size
  unsigned seed = 1;     ///< for the distortion
  double footing_half_width =
      0.5; ///< Footing: half width B/2 [m] (the mesh has a symmetry plane x0)
  /// dim 2 only: axisymmetric about the y axis (x = r >= 0). The hoop strain u_r / r enters
  /// the strain and every volume and face integral carries 2 pi r: forces are totals over the
  /// full circle [N]. Box: a solid cylinder (x0 the axis); Footing: a circular footing of
  /// radius footing_half_width; QuarterRing: a hollow sphere.
  bool axisymmetric = false;
};

enum class BcKind {
  Displacement, ///< prescribed displacement component: value + rate t
  Pressure,     ///< normal pressure (compression positive) on the face: value + rate t
  Traction,     ///< traction component along an axis: value + rate t [Pa]
};

struct BoundaryCondition {
  std::string face;
  BcKind kind = BcKind::Displacement;
  int component = 0; ///< 0 x, 1 y, 2 z (Displacement, Traction)
  double value = 0;  ///< value at t = 0 [m or Pa]
  double rate = 0;   ///< change per unit load factor (pseudo-time) [m or Pa]
  /// Optional piecewise-linear history (t, value) pairs, replacing value + rate t.
  std::vector<std::array<double, 2>> table;
  SourceLocation where; ///< the entry in the input file, for messages
  [[nodiscard]] double at(double t) const;
};

/// A stress-path control (docs/fem.md): a normal pressure of unknown magnitude on `faces`,
/// found by the global Newton together with the displacements, such that the held quantity
///   g(avg sigma, avg eps) = g(t = 0) + value + rate t
/// where avg is the volume average over the body (compression positive). The targets are the
/// element-test driver's conditions: p, q (axial minus mean lateral), eps_v, and q - slope p
/// (a straight path dq/dp = slope).
enum class ControlHold { P, Q, EpsV, Path };

struct ControlConfig {
  std::vector<std::string> faces;
  ControlHold hold = ControlHold::P;
  int axial = 0;        ///< axis of q (Voigt index 0, 1, 2)
  double slope = 0;     ///< Path: dq/dp
  double pressure0 = 0; ///< the pressure at t = 0 [Pa], compression positive
  double value = 0;     ///< change of the held quantity at t = 0 [Pa or -]
  double rate = 0;      ///< its change per unit load factor
  SourceLocation where;
};

enum class InitialStress { None, Isotropic, Geostatic };

struct InitialConfig {
  InitialStress kind = InitialStress::None;
  double p0 = 1e5;        ///< Isotropic: mean stress [Pa]
  double ocr = 1;         ///< pc / (stress ellipse through the initial state) [-]
  double e0 = 0.6;        ///< initial void ratio
  double k0 = 1;          ///< Geostatic: sigma_h / sigma_v
  double unit_weight = 0; ///< Geostatic: gamma [N/m^3]; also the body force in the balance
  double surcharge = 0;   ///< Geostatic: vertical stress at the top surface [Pa]
};

struct MaterialConfig {
  /// Built through the registry (model.hpp) from the `material` section (and `integrator`).
  constitutive::MaterialPtr law;
};

struct LoadingConfig {
  /// The load factor (glossary `load_factor`: the dimensionless pseudo-time at which boundary
  /// loads and prescribed paths are evaluated) runs from 0 to load_factor_end.
  double load_factor_end = 1;
  double load_step = 0.1;      ///< first load-factor step
  double load_step_min = 1e-6; ///< smallest step before the run gives up
  double load_step_max = 0.1;
  double growth = 1.5;     ///< step factor after an easy step
  int easy_iterations = 4; ///< a step with at most this many Newton iterations is easy
  long max_steps = 100000; ///< load-step attempts before the run stops as failed
  double cut = 0.5;        ///< step factor after Newton failure (a point's own factor if smaller)
};

enum class LinearSolver { GmresAmg, Direct };

/// When the AMG hierarchy is rebuilt from the current tangent. The hierarchy of an older
/// tangent is still a fixed linear preconditioner, so GMRES converges to the same tolerance
/// with any choice; only the iteration count and time differ.
enum class AmgRebuild {
  Iteration, ///< at every linear solve of a new matrix (every Newton iteration)
  Step,      ///< at the predictor of every load step, reused by its corrections
  Adaptive,  ///< only when the Krylov count exceeds amg_growth x the count right after the
             ///< last build, or a solve fails (then retried once with a fresh build)
};

struct SolverConfig {
  double tolerance = 1e-10;     ///< ||R|| / max(||f_int||, ||f_ext||) for convergence
  double abs_tolerance = 1e-14; ///< absolute floor on ||R|| [N]
  int max_iterations = 15;
  bool line_search = true;
  int max_line_search = 6; ///< halvings of the Newton step
  LinearSolver linear = LinearSolver::GmresAmg;
  double linear_tolerance = 1e-12; ///< relative to the right-hand side
  int linear_max_iterations = 2000;
  AmgRebuild amg_rebuild = AmgRebuild::Adaptive;
  double amg_growth = 1.5;
};

struct OutputConfig {
  std::string directory = "."; ///< VTU/PVTU and the record go here
  std::string stem = "fem";    ///< file stem (input key: basename)
  int vtu_every = 0;           ///< write VTU every n steps (0: only at the end)
  bool vtu = true;
  bool write_record = true;   ///< HDF5 record <stem>.h5 (rank 0)
  std::string monitor_face;   ///< face whose resultant force and mean displacement are the curve
  int monitor_component = -1; ///< component of load/settlement (-1: the face's outward normal)
};

struct FemConfig {
  MeshConfig mesh;
  std::vector<BoundaryCondition> boundary;
  std::vector<ControlConfig> controls;
  InitialConfig initial;
  MaterialConfig material;
  LoadingConfig loading;
  SolverConfig solver;
  OutputConfig output;
};

} // namespace clastic::fem
