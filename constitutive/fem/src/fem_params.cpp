// Declared parameters of `clastic fem` files and their relations (docs/fem.md).
#include "clastic/fem/fem_params.hpp"

#include "clastic/core/error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace clastic::fem {

namespace {
constexpr double inf = std::numeric_limits<double>::infinity();

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v)
    s += (s.empty() ? "" : ", ") + x;
  return s;
}
} // namespace

const ParamTable& mesh_param_table() {
  static const ParamTable t(
      "fem.mesh",
      "The `mesh:` section of a `clastic fem` file: geometry, element and refinement. 2-D is "
      "plane strain in x-y.",
      {
          integer("dim", 3, 2, 3, "space dimension (2: plane strain)"),
          integer("degree", 1, 1, 2, "Lagrange element degree: 1 (Q1) or 2 (Q2)"),
          choice("shape", {"box", "quarter_ring", "footing"}, "box",
                 "box (faces x0 x1 y0 y1 z0 z1); quarter_ring (inner outer x0 y0 z0: Lame "
                 "problems); footing (box whose top is split into footing and surface)"),
          positive("lx", "m", 1.0, "box/footing extent along x"),
          positive("ly", "m", 1.0, "box/footing extent along y"),
          positive("lz", "m", 1.0, "box/footing extent along z (3-D)"),
          integer("nx", 1, 1, 4096, "box/footing initial cells along x"),
          integer("ny", 1, 1, 4096, "box/footing initial cells along y"),
          integer("nz", 1, 1, 4096, "box/footing initial cells along z (3-D)"),
          positive("inner_radius", "m", 0.1, "quarter_ring inner radius a"),
          positive("outer_radius", "m", 0.2, "quarter_ring outer radius b"),
          integer("ring_cells", 0, 0, 4096,
                  "quarter_ring initial cells around (0: least aspect ratio, 2-D only)"),
          integer("refinements", 0, 0, 12, "global refinements of the initial mesh"),
          real("distortion", "-", 0.0, 0.0, 0.4,
               "random move of interior vertices, fraction of the local cell size (patch tests)"),
          integer("seed", 1, 0, 1000000000, "random seed of the distortion"),
          positive("footing_half_width", "m", 0.5,
                   "footing: half width B/2 of the loaded strip (square in 3-D) at x0 (and y0)"),
          boolean("axisymmetric", false,
                  "dim 2 only: axisymmetric about the y axis (x = r; hoop strain u_r / r, "
                  "integrals over the full circle); box = cylinder, footing = circular, "
                  "quarter_ring = hollow sphere"),
      });
  return t;
}

const ParamTable& boundary_param_table() {
  static const ParamTable t(
      "fem.boundary[]",
      "One item of the `boundary:` list: one prescribed quantity on one face, value + rate t "
      "(t the load factor of `loading`, a dimensionless pseudo-time), or a piecewise-linear "
      "`table: [t0, v0, t1, v1, ...]`. "
      "Faces without an item are traction free.",
      {
          text("face", std::nullopt, "face name (see mesh.shape)"),
          choice("kind", {"displacement", "pressure", "traction"}, std::nullopt,
                 "displacement component [m]; normal pressure, compression positive [Pa]; "
                 "traction component [Pa]"),
          choice("component", {"x", "y", "z"}, "x", "axis of a displacement or traction"),
          real("value", "m or Pa", 0.0, -inf, inf, "value at t = 0", true, true),
          real("rate", "m or Pa", 0.0, -inf, inf, "change per unit load factor", true, true),
      });
  return t;
}

const ParamTable& initial_stress_param_table() {
  static const ParamTable t(
      "fem.initial_stress",
      "The `initial_stress:` section: the state the material starts from. The boundary "
      "conditions at t = 0 must balance it (e.g. pressure p0 on traction faces).",
      {
          choice("kind", {"none", "isotropic", "geostatic"}, "none",
                 "none (zero stress: linear_elastic only), isotropic p0, or geostatic "
                 "sigma_v = surcharge + unit_weight (top - depth), sigma_h = k0 sigma_v"),
          positive("p0", "Pa", 1e5, "isotropic: mean effective stress"),
          real("ocr", "-", 1.0, 1.0, 1e6,
               "pc over the size of the yield ellipse through the initial stress"),
          positive("e0", "-", 0.6, "initial void ratio (Cam Clay models)"),
          positive("k0", "-", 1.0, "geostatic: sigma_h / sigma_v"),
          real("unit_weight", "N/m^3", 0.0, 0.0, 1e6,
               "geostatic: effective unit weight, also the body force in the balance"),
          real("surcharge", "Pa", 0.0, 0.0, inf, "geostatic: vertical stress at the top"),
      });
  return t;
}

const ParamTable& loading_param_table() {
  static const ParamTable t =
      ParamTable(
          "fem.loading",
          "The `loading:` section: the load factor (the pseudo-time at which boundary loads and "
          "prescribed paths are evaluated, dimensionless) from 0 to load_factor_end in "
          "automatically sized steps, cut back when a point asks for it or Newton fails, grown "
          "after easy steps.",
          {
              positive("load_factor_end", "-", 1.0, "final load factor"),
              positive("load_step", "-", 0.1, "first load-factor step"),
              positive("load_step_min", "-", 1e-6,
                       "smallest load-factor step before the run stops as failed"),
              positive("load_step_max", "-", 0.1, "largest load-factor step"),
              real("growth", "-", 1.5, 1.0, 10.0, "step factor after an easy step"),
              integer("easy_iterations", 4, 0, 100, "Newton iterations of an easy step"),
              real("cut", "-", 0.5, 0.01, 0.99, "step factor after a failed step", false, false),
              integer("max_steps", 100000, 1, 100000000,
                      "load-step attempts (converged and rejected) before the run stops as "
                      "failed; load_factor_end / load_step_max must not exceed it"),
          })
          .renamed("t_end", "load_factor_end")
          .renamed("dt", "load_step")
          .renamed("dt_min", "load_step_min")
          .renamed("dt_max", "load_step_max");
  return t;
}

const ParamTable& solver_param_table() {
  static const ParamTable t(
      "fem.solver",
      "The `solver:` section: global Newton with the consistent tangent and a residual-decrease "
      "line search; Trilinos linear algebra.",
      {
          real("tolerance", "-", 1e-10, 1e-15, 1e-2,
               "converged when ||R|| <= tolerance max(||f_int||, ||f_ext||)"),
          real("abs_tolerance", "N", 1e-14, 0.0, inf, "absolute floor on ||R||"),
          integer("max_iterations", 15, 1, 200, "Newton iterations before the step is cut"),
          boolean("line_search", true, "halve the Newton step until the residual decreases"),
          integer("max_line_search", 6, 1, 30, "line-search halvings"),
          choice("linear_solver", {"gmres_amg", "direct"}, "gmres_amg",
                 "GMRES with Trilinos ML algebraic multigrid, or a direct solve (Amesos KLU)"),
          real("linear_tolerance", "-", 1e-12, 1e-16, 1e-2, "Krylov tolerance relative to ||b||"),
          integer("linear_max_iterations", 2000, 1, 1000000, "Krylov iterations"),
          choice("amg_rebuild", {"iteration", "step", "adaptive"}, "adaptive",
                 "AMG hierarchy rebuilt at every Newton iteration, at every load step, or only "
                 "when the Krylov count exceeds amg_growth times the count after the last build"),
          real("amg_growth", "-", 1.5, 1.0, 100.0,
               "adaptive: rebuild when the Krylov count grows by this factor", false, true),
      });
  return t;
}

const ParamTable& output_param_table() {
  static const ParamTable t =
      ParamTable(
          "fem.output", "The `output:` section: VTU/PVTU fields and the HDF5 record of the curve.",
          {
              text("directory", ".", "where outputs go (created if missing)"),
              text("basename", "fem", "file stem of VTU/PVTU/PVD and the record <basename>.h5"),
              boolean("vtu", true, "write VTU/PVTU (last converged state always, when true)"),
              integer("vtu_every", 0, 0, 1000000, "also every n converged steps (0: off)"),
              boolean("write_record", true, "write the HDF5 record (rank 0)"),
              text("monitor_face", "",
                   "face whose resultant force and mean displacement are "
                   "recorded as load and settlement (empty: none)"),
              choice("monitor_component", {"normal", "x", "y", "z"}, "normal",
                     "component of load and settlement; normal: into the body"),
          })
          // `record` is the glossary's path of a record.
          .renamed("record", "write_record");
  return t;
}

const ParamTable& control_param_table() {
  static const ParamTable t(
      "fem.controls[]",
      "One item of the `controls:` list: a normal pressure of unknown magnitude on `faces` (a "
      "YAML list of face names), solved by the global Newton together with the displacements "
      "so that a volume-averaged quantity follows g(t) = g(0) + value + rate t: the element-test "
      "driver's stress-path conditions on the FE specimen.",
      {
          choice("hold", {"p", "q", "eps_v", "path"}, std::nullopt,
                 "p (constant mean stress), q = sigma_axial - mean lateral, eps_v (undrained, "
                 "isochoric), path: q - slope p (a straight path dq/dp = slope)"),
          choice("axial", {"x", "y", "z"}, "x", "axial direction of q (y in axisymmetry)"),
          real("slope", "-", 0.0, -inf, inf, "path: dq/dp", true, true),
          real("pressure0", "Pa", std::nullopt, -inf, inf,
               "the pressure on the faces at t = 0 (it must balance the initial stress)", true,
               true),
          real("value", "Pa or -", 0.0, -inf, inf, "change of the held quantity at t = 0", true,
               true),
          real("rate", "Pa or -", 0.0, -inf, inf, "its change per unit load factor", true, true),
      });
  return t;
}

std::vector<const ParamTable*> fem_param_tables() {
  // The material tables are the registry's (constitutive/model.hpp; `clastic params` lists them).
  return {&mesh_param_table(),    &initial_stress_param_table(), &boundary_param_table(),
          &control_param_table(), &loading_param_table(),        &solver_param_table(),
          &output_param_table()};
}

namespace {

std::vector<std::string> faces_of(const MeshConfig& m) {
  switch (m.shape) {
  case Shape::Box:
    return m.dim == 2 ? std::vector<std::string>{"x0", "x1", "y0", "y1"}
                      : std::vector<std::string>{"x0", "x1", "y0", "y1", "z0", "z1"};
  case Shape::QuarterRing:
    return m.dim == 2 ? std::vector<std::string>{"inner", "outer", "x0", "y0"}
                      : std::vector<std::string>{"inner", "outer", "x0", "y0", "z0"};
  case Shape::Footing:
    return m.dim == 2
               ? std::vector<std::string>{"x0", "x1", "y0", "footing", "surface"}
               : std::vector<std::string>{"x0", "x1", "y0", "y1", "z0", "footing", "surface"};
  }
  return {};
}

MeshConfig read_mesh(const ParamValues& v) {
  MeshConfig m;
  m.dim = static_cast<int>(v.integer("dim"));
  m.degree = static_cast<int>(v.integer("degree"));
  const auto& s = v.text("shape");
  m.shape = s == "box" ? Shape::Box : s == "quarter_ring" ? Shape::QuarterRing : Shape::Footing;
  m.size = {v.real("lx"), v.real("ly"), v.real("lz")};
  m.cells = {static_cast<int>(v.integer("nx")), static_cast<int>(v.integer("ny")),
             static_cast<int>(v.integer("nz"))};
  m.inner_radius = v.real("inner_radius");
  m.outer_radius = v.real("outer_radius");
  m.ring_cells = static_cast<int>(v.integer("ring_cells"));
  m.refinements = static_cast<int>(v.integer("refinements"));
  m.distortion = v.real("distortion");
  m.seed = static_cast<unsigned>(v.integer("seed"));
  m.footing_half_width = v.real("footing_half_width");
  m.axisymmetric = v.boolean("axisymmetric");
  v.require(!m.axisymmetric || m.dim == 2, "axisymmetric", "needs the r-z plane",
            "dim: 2 (x = r, y = z)");
  if (m.shape == Shape::QuarterRing)
    v.require(m.outer_radius > m.inner_radius, "outer_radius", "must exceed inner_radius",
              fmt::format("> {}", m.inner_radius));
  if (m.shape == Shape::Footing) {
    v.require(m.footing_half_width < m.size[0], "footing_half_width", "must be inside the box",
              fmt::format("< lx = {}", m.size[0]));
    if (m.dim == 3)
      v.require(m.footing_half_width < m.size[1], "footing_half_width", "must be inside the box",
                fmt::format("< ly = {}", m.size[1]));
  }
  // A parameter the chosen shape does not use is an error, never silently ignored.
  const bool ring = m.shape == Shape::QuarterRing;
  for (const char* k : {"lx", "ly", "lz", "nx", "ny", "nz"})
    v.require(!(ring && v.given(k)), k, "not used by shape: quarter_ring",
              "inner_radius, outer_radius, ring_cells");
  for (const char* k : {"inner_radius", "outer_radius", "ring_cells"})
    v.require(ring || !v.given(k), k, "not used by shape: " + s, "shape: quarter_ring");
  if (m.dim == 2)
    for (const char* k : {"lz", "nz"})
      v.require(!v.given(k), k, "not used in 2-D", "remove it, or set dim: 3");
  v.require(m.shape == Shape::Footing || !v.given("footing_half_width"), "footing_half_width",
            "not used by shape: " + s, "shape: footing");
  v.require(!(ring && m.dim == 3 && v.given("ring_cells")), "ring_cells",
            "not used in 3-D (deal.II's eighth shell has a fixed coarse mesh)", "dim: 2");
  return m;
}

BoundaryCondition read_bc(const Section& item, const MeshConfig& mesh, ParamValues* keep) {
  const auto v = item.read(boundary_param_table(), {"table"});
  BoundaryCondition bc;
  bc.face = v.text("face");
  const auto faces = faces_of(mesh);
  v.require(std::find(faces.begin(), faces.end(), bc.face) != faces.end(), "face",
            "no such face on this mesh", "one of: " + join(faces));
  const auto& k = v.text("kind");
  bc.kind = k == "displacement" ? BcKind::Displacement
            : k == "pressure"   ? BcKind::Pressure
                                : BcKind::Traction;
  bc.component = v.text("component")[0] - 'x';
  v.require(bc.kind != BcKind::Pressure || !v.given("component"), "component",
            "a pressure acts along the normal", "remove component, or use kind: traction");
  v.require(bc.kind == BcKind::Pressure || v.given("component"), "kind",
            "a " + k + " needs its component", "component: x, y or z");
  v.require(bc.component < mesh.dim, "component", "no such axis in 2-D", "x or y");
  bc.value = v.real("value");
  bc.rate = v.real("rate");
  bc.where = item.where();
  if (item.has("table")) {
    v.require(!v.given("value") && !v.given("rate"), "value", "given together with table",
              "either value + rate or table");
    const auto r = item.reals("table");
    if (r.size() < 4 || r.size() % 2)
      item.fail("table", fmt::format("<{} numbers>", r.size()),
                "not a list of (load factor t, value) pairs",
                "t0, v0, t1, v1, ... with at least two pairs");
    for (std::size_t i = 0; i < r.size(); i += 2) {
      if (i && !(r[i] > r[i - 2]))
        item.fail("table", fmt::format("{}", r[i]), "load factors must increase",
                  "increasing t (load factor)");
      if (!std::isfinite(r[i]) || !std::isfinite(r[i + 1]))
        item.fail("table", fmt::format("{}", r[i]), "not finite", "finite numbers");
      bc.table.push_back({r[i], r[i + 1]});
    }
  }
  if (keep) *keep = v;
  return bc;
}

ControlConfig read_control(const Section& item, const MeshConfig& mesh, ParamValues* keep) {
  const auto v = item.read(control_param_table(), {"faces"});
  ControlConfig c;
  const auto& h = v.text("hold");
  c.hold = h == "p"       ? ControlHold::P
           : h == "q"     ? ControlHold::Q
           : h == "eps_v" ? ControlHold::EpsV
                          : ControlHold::Path;
  c.axial = v.text("axial")[0] - 'x';
  v.require(c.axial < mesh.dim || mesh.axisymmetric, "axial", "no such axis in plane strain",
            "x or y");
  c.slope = v.real("slope");
  v.require(c.hold == ControlHold::Path || !v.given("slope"), "slope", "used only by hold: path",
            "remove slope, or hold: path");
  v.require(c.hold != ControlHold::Path || v.given("slope"), "hold", "path needs its slope",
            "slope: dq/dp");
  c.pressure0 = v.real("pressure0");
  c.value = v.real("value");
  c.rate = v.real("rate");
  c.where = item.where();
  const auto faces = faces_of(mesh);
  const auto node = item.has("faces") ? item.node()["faces"] : YAML::Node();
  if (!node || !node.IsSequence() || node.size() == 0)
    item.fail("faces", node && node.IsScalar() ? node.Scalar() : "", "not a list of faces",
              "e.g. faces: [y1, z1], from: " + join(faces));
  for (const auto& f : node) {
    const auto name = f.IsScalar() ? f.Scalar() : std::string();
    if (std::find(faces.begin(), faces.end(), name) == faces.end())
      item.fail("faces", name, "no such face on this mesh", "one of: " + join(faces));
    if (std::find(c.faces.begin(), c.faces.end(), name) != c.faces.end())
      item.fail("faces", name, "listed twice", "each face once");
    c.faces.push_back(name);
  }
  if (keep) *keep = v;
  return c;
}

} // namespace

double BoundaryCondition::at(double t) const {
  if (table.empty()) return value + rate * t;
  // Piecewise linear, held constant outside the table.
  if (t <= table.front()[0]) return table.front()[1];
  for (std::size_t i = 1; i < table.size(); ++i)
    if (t <= table[i][0]) {
      const double w = (t - table[i - 1][0]) / (table[i][0] - table[i - 1][0]);
      return (1 - w) * table[i - 1][1] + w * table[i][1];
    }
  return table.back()[1];
}

FemConfig read_fem_config(const Section& root, std::vector<ParamValues>* values) {
  root.only_keys({"mesh", "material", "integrator", "initial_stress", "boundary", "controls",
                  "loading", "solver", "output"});
  FemConfig c;
  const auto keep = [&](const ParamValues& v) {
    if (values) values->push_back(v);
  };

  const auto mv = root.child("mesh").read(mesh_param_table());
  keep(mv);
  c.mesh = read_mesh(mv);

  // material: through the registry (its `model` key chooses the table; model.hpp).
  const auto matv = constitutive::read_material(root.child("material"));
  keep(matv);
  const auto& model = constitutive::material_model(constitutive::model_name(matv));
  constitutive::StepOptions integrator;
  if (model.uses_integrator) {
    const auto iv = root.has("integrator")
                        ? root.child("integrator").read(constitutive::integrator_param_table())
                        : constitutive::integrator_param_table().defaults();
    keep(iv);
    integrator = constitutive::step_options_from(iv);
  } else if (root.has("integrator")) {
    root.child("integrator")
        .fail("", "", "not used by material.model: " + model.name, "remove the integrator section");
  }
  c.material.law = model.build(matv, integrator);
  const bool confined = c.material.law->needs_confinement();

  const auto isec = root.optional_child("initial_stress");
  const auto iv =
      isec ? isec->read(initial_stress_param_table()) : initial_stress_param_table().defaults();
  keep(iv);
  const auto& ik = iv.text("kind");
  c.initial.kind = ik == "none"        ? InitialStress::None
                   : ik == "isotropic" ? InitialStress::Isotropic
                                       : InitialStress::Geostatic;
  c.initial.p0 = iv.real("p0");
  c.initial.ocr = iv.real("ocr");
  c.initial.e0 = iv.real("e0");
  c.initial.k0 = iv.real("k0");
  c.initial.unit_weight = iv.real("unit_weight");
  c.initial.surcharge = iv.real("surcharge");
  // Cam Clay is undefined at p = 0 (the flow direction vanishes at the origin; docs/fem.md).
  if (isec)
    iv.require(!confined || ik != "none", "kind",
               "material.model: " + model.name + " needs a non-zero initial stress",
               "isotropic or geostatic");
  else if (confined)
    root.fail("", "", "material.model: " + model.name + " needs an initial_stress section",
              "initial_stress: {kind: isotropic, p0: ...}");
  if (ik == "geostatic" && confined)
    iv.require(c.initial.surcharge > 0, "surcharge",
               model.name +
                   " needs a positive stress at the top surface (p = 0 is outside its domain)",
               "> 0 Pa");
  if (ik == "geostatic")
    iv.require(c.mesh.shape != Shape::QuarterRing, "kind", "geostatic needs a level top face",
               "mesh.shape: box or footing");
  if (root.has("boundary")) {
    for (const auto& item : root.child("boundary").items()) {
      ParamValues v;
      c.boundary.push_back(read_bc(item, c.mesh, &v));
      keep(v);
    }
  }

  // On the axis r = 0 the hoop strain u_r / r is bounded only if u_r = 0 there.
  if (c.mesh.axisymmetric) {
    bool held = false;
    for (const auto& bc : c.boundary)
      held = held || (bc.face == "x0" && bc.kind == BcKind::Displacement && bc.component == 0 &&
                      bc.table.empty() && bc.value == 0 && bc.rate == 0);
    if (!held)
      root.child("mesh").fail("axisymmetric", "true", "the axis (face x0, r = 0) needs u_r = 0",
                              "a boundary item {face: x0, kind: displacement, component: x}");
  }

  if (root.has("controls")) {
    for (const auto& item : root.child("controls").items()) {
      ParamValues v;
      c.controls.push_back(read_control(item, c.mesh, &v));
      keep(v);
      // A control face carries only the control's pressure.
      for (const auto& f : c.controls.back().faces) {
        for (const auto& bc : c.boundary)
          if (bc.face == f && bc.kind != BcKind::Displacement)
            item.fail("faces", f, "also loaded by the boundary item at " + bc.where.str(),
                      "a face with a control has no pressure or traction item");
        for (std::size_t k = 0; k + 1 < c.controls.size(); ++k)
          for (const auto& g : c.controls[k].faces)
            if (g == f)
              item.fail("faces", f, "already in the control at " + c.controls[k].where.str(),
                        "each face in one control");
      }
    }
  }

  const auto lsec = root.optional_child("loading");
  const auto lv = lsec ? lsec->read(loading_param_table()) : loading_param_table().defaults();
  keep(lv);
  c.loading.load_factor_end = lv.real("load_factor_end");
  c.loading.load_step = lv.real("load_step");
  c.loading.load_step_min = lv.real("load_step_min");
  c.loading.load_step_max = lv.real("load_step_max");
  c.loading.growth = lv.real("growth");
  c.loading.easy_iterations = static_cast<int>(lv.integer("easy_iterations"));
  c.loading.max_steps = lv.integer("max_steps");
  // A run that cannot reach load_factor_end within its step cap would run for ever (1e300).
  lv.require(c.loading.load_factor_end / c.loading.load_step_max <= double(c.loading.max_steps),
             "load_factor_end",
             fmt::format("load_factor_end / load_step_max = {:.3g} steps exceed max_steps = {}",
                         c.loading.load_factor_end / c.loading.load_step_max, c.loading.max_steps),
             "load_factor_end <= max_steps x load_step_max (raise max_steps or load_step_max)");
  c.loading.cut = lv.real("cut");
  lv.require(c.loading.load_step_min <= c.loading.load_step, "load_step_min",
             "larger than load_step", fmt::format("<= load_step = {}", c.loading.load_step));
  lv.require(c.loading.load_step <= c.loading.load_step_max, "load_step",
             "larger than load_step_max",
             fmt::format("<= load_step_max = {}", c.loading.load_step_max));

  const auto ssec = root.optional_child("solver");
  const auto sv = ssec ? ssec->read(solver_param_table()) : solver_param_table().defaults();
  keep(sv);
  c.solver.tolerance = sv.real("tolerance");
  c.solver.abs_tolerance = sv.real("abs_tolerance");
  c.solver.max_iterations = static_cast<int>(sv.integer("max_iterations"));
  c.solver.line_search = sv.boolean("line_search");
  c.solver.max_line_search = static_cast<int>(sv.integer("max_line_search"));
  c.solver.linear =
      sv.text("linear_solver") == "direct" ? LinearSolver::Direct : LinearSolver::GmresAmg;
  c.solver.linear_tolerance = sv.real("linear_tolerance");
  c.solver.linear_max_iterations = static_cast<int>(sv.integer("linear_max_iterations"));
  const auto& ar = sv.text("amg_rebuild");
  c.solver.amg_rebuild = ar == "iteration" ? AmgRebuild::Iteration
                         : ar == "step"    ? AmgRebuild::Step
                                           : AmgRebuild::Adaptive;
  c.solver.amg_growth = sv.real("amg_growth");

  const auto osec = root.optional_child("output");
  const auto ov = osec ? osec->read(output_param_table()) : output_param_table().defaults();
  keep(ov);
  c.output.directory = ov.text("directory");
  c.output.stem = ov.text("basename");
  c.output.vtu = ov.boolean("vtu");
  c.output.vtu_every = static_cast<int>(ov.integer("vtu_every"));
  c.output.write_record = ov.boolean("write_record");
  c.output.monitor_face = ov.text("monitor_face");
  const auto& mc = ov.text("monitor_component");
  c.output.monitor_component = mc == "normal" ? -1 : mc[0] - 'x';
  if (!c.output.monitor_face.empty()) {
    const auto faces = faces_of(c.mesh);
    ov.require(std::find(faces.begin(), faces.end(), c.output.monitor_face) != faces.end(),
               "monitor_face", "no such face on this mesh", "one of: " + join(faces));
  }
  ov.require(c.output.monitor_component < c.mesh.dim, "monitor_component", "no such axis in 2-D",
             "normal, x or y");
  ov.require(!c.output.stem.empty() && c.output.stem.find('/') == std::string::npos, "basename",
             "must be a plain file stem", "letters, digits, _ and -");
  return c;
}

} // namespace clastic::fem
