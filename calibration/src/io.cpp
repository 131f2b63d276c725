// The calibration input, record and emitted material (io.hpp).
#include "clastic/calibration/io.hpp"

#include "clastic/constitutive/model.hpp"
#include "clastic/core/error.hpp"
#include "clastic/core/input.hpp"
#include "clastic/core/record.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <limits>

namespace clastic::calibration {

namespace {
constexpr double inf = std::numeric_limits<double>::infinity();
} // namespace

const ParamTable& free_param_table() {
  static const ParamTable t(
      "free[]", "A free parameter of the material (docs/calibration.md).",
      {
          text("name", std::nullopt, "a real parameter of the material's model"),
          real("lo", "-", std::nullopt, -inf, inf,
               "lower bound (the parameter's unit; of the fraction with fraction_of)", true, true),
          real("hi", "-", std::nullopt, -inf, inf, "upper bound", true, true),
          choice("scale", {"log", "linear"}, "log",
                 "optimisation variable: log(value) (positive bounds) or the value"),
          text("fraction_of", "",
               "fit the value as a fraction of this parameter (bounds on the fraction), e.g. "
               "kappa of lambda: kappa < lambda by construction"),
      });
  return t;
}

const ParamTable& data_param_table() {
  static const ParamTable t(
      "data[]", "A record and the paths taken from it (`stages: [...]`, `probes: [...]`).",
      {
          text("record", "",
               "a `clastic lab` or `clastic element-test` record (relative to the input file)"),
          text("run", "",
               "in a study (`clastic study`, docs/study.md): one of the study's laboratory runs "
               "by name, instead of record"),
          real("p_min", "Pa", 0.0, 0.0, inf, "rows below this mean stress are left out"),
          real("breakage_stop", "-", 0.0, 0.0, 1.0,
               "probes: rows after this further breakage (fraction of all bonds) are left out; 0: "
               "all",
               false, true),
      });
  return t;
}

const ParamTable& scales_param_table() {
  static const ParamTable t(
      "scales", "The scale of each residual quantity: residual = (model - observed) / scale.",
      {
          positive("e", "-", 0.01, "void ratio"),
          positive("eps_v", "-", 1e-3, "volumetric strain"),
          positive("eps_q", "-", 1e-3, "shear strain"),
          positive("p", "Pa", 1e6, "mean stress"),
          positive("q", "Pa", 1e6, "deviator stress"),
          positive("breakage", "-", 0.01, "fraction of bonds broken"),
      });
  return t;
}

const ParamTable& forward_param_table() {
  static const ParamTable t(
      "forward", "The forward model: each path replayed by the element-test driver.",
      {
          integer("increments", 200, 4, 1000000, "driver increments per path"),
          positive("pc_ratio", "-", 1.0,
                   "pc at a path's start = pc_ratio x the largest p of the history before it"),
      });
  return t;
}

const ParamTable& optimiser_param_table() {
  static const ParamTable t(
      "optimiser", "NLopt multi-start (docs/calibration.md).",
      {
          integer("starts", 20, 1, 100000,
                  "local starts: the given values, then scrambled Halton points"),
          integer("seed", 1, 0, 4294967295L, "seed of the starts and of the global method"),
          integer("max_evaluations", 4000, 10, 100000000, "objective evaluations per start"),
          real("tolerance", "-", 1e-12, 1e-16, 1e-2,
               "relative tolerance on variables and objective"),
          boolean("global_check", true, "cross-check with CRS2 over the whole box"),
          boolean("profiles", true,
                  "profile the objective along each free parameter (the others re-optimised)"),
          integer("threads", 1, 1, 1024, "starts run on this many threads"),
      });
  return t;
}

const ParamTable& contours_param_table() {
  static const ParamTable t(
      "contours",
      "Yield surfaces from the probes' breakage contours (`levels: [...]`, fractions; "
      "docs/calibration-contours.md).",
      {
          choice("basis", {"intact", "points"}, "intact",
                 "levels as fractions of the bonds intact at the probe's start, or of all bonds"),
      });
  return t;
}

std::vector<const ParamTable*> calibration_param_tables() {
  return {&free_param_table(),    &data_param_table(),      &scales_param_table(),
          &forward_param_table(), &optimiser_param_table(), &contours_param_table()};
}

namespace {

std::vector<std::string> string_list(const Section& item, const std::string& key) {
  std::vector<std::string> out;
  if (!item.has(key)) return out;
  const YAML::Node n = item.node()[key];
  if (!n.IsSequence())
    throw InputError(item.where(n), item.key_path(key), n.IsScalar() ? n.Scalar() : "<mapping>",
                     "expected a list", "[name, ...]");
  for (const auto& x : n) {
    if (!x.IsScalar())
      throw InputError(item.where(x), item.key_path(key), "<not a scalar>", "expected a name",
                       "[name, ...]");
    out.push_back(x.Scalar());
  }
  return out;
}

} // namespace

CalibrationInput read_calibration(const InputFile& input, const RunRecords& runs) {
  CalibrationInput in;
  CalibrationSetup& s = in.setup;
  const Section root = input.root();
  root.only_keys({"material", "free", "data", "scales", "forward", "optimiser", "contours"});

  // The material: its model, the values it gives (fixed ones and the free ones' starts).
  const Section msec = root.child("material");
  const ParamValues mat = constitutive::read_material(msec);
  s.model = constitutive::model_name(mat);
  const auto& model = constitutive::material_model(s.model);
  const ParamTable& table = model.table();
  (void)constitutive::build_material(mat); // its relations hold at the start
  // The free parameters.
  const Section fsec = root.child("free");
  const auto fitems = fsec.items();
  if (fitems.empty())
    throw InputError(fsec.where(), fsec.path(), "<empty list>", "no free parameter",
                     "a list of {name, lo, hi}");
  std::vector<std::string> reals;
  for (const auto& sp : table.specs())
    if (sp.kind == ParamKind::Real) reals.push_back(sp.name);
  for (const Section& item : fitems) {
    const ParamValues v = item.read(free_param_table());
    FreeParameter f;
    f.name = v.text("name");
    f.lo = v.real("lo");
    f.hi = v.real("hi");
    f.log = v.text("scale") == "log";
    f.fraction_of = v.text("fraction_of");
    const ParamSpec* spec = table.find(f.name);
    std::string allowed;
    for (const auto& n : reals)
      allowed += (allowed.empty() ? "" : ", ") + n;
    v.require(spec && spec->kind == ParamKind::Real, "name",
              "not a real parameter of model " + s.model, "one of: " + allowed);
    for (const auto& g : s.free)
      v.require(g.name != f.name, "name", "given twice", "each parameter once");
    v.require(f.lo < f.hi, "lo", "must be below hi", fmt::format("lo < {}", f.hi));
    v.require(!f.log || f.lo > 0, "lo", "a log-scaled parameter needs a positive lower bound",
              "lo > 0, or scale: linear");
    if (!f.fraction_of.empty()) {
      v.require(f.fraction_of != f.name && table.find(f.fraction_of) &&
                    table.find(f.fraction_of)->kind == ParamKind::Real,
                "fraction_of", "not another real parameter of model " + s.model,
                "one of: " + allowed);
    } else {
      const auto inside = [&](double x) {
        const bool lo_ok = spec->lo_open ? x > spec->lo : x >= spec->lo;
        const bool hi_ok = spec->hi_open ? x < spec->hi : x <= spec->hi;
        return lo_ok && hi_ok;
      };
      v.require(inside(f.lo), "lo", "outside the declared bounds of " + f.name, spec->allowed());
      v.require(inside(f.hi), "hi", "outside the declared bounds of " + f.name, spec->allowed());
    }
    s.free.push_back(f);
    in.values.push_back(v);
  }
  // Fixed values: those the file gives; start values: the material's value of each free one.
  for (const auto& sp : table.specs()) {
    const bool is_free = std::any_of(s.free.begin(), s.free.end(),
                                     [&](const FreeParameter& f) { return f.name == sp.name; });
    const bool is_ref = std::any_of(s.free.begin(), s.free.end(), [&](const FreeParameter& f) {
      return f.fraction_of == sp.name;
    });
    if (sp.name == "model") continue;
    if (sp.kind == ParamKind::Real && (mat.given(sp.name) || is_free || is_ref))
      s.fixed[sp.name] = mat.real(sp.name);
    else if (sp.kind != ParamKind::Real && mat.given(sp.name))
      s.texts[sp.name] = mat.text(sp.name);
    if (mat.given(sp.name)) in.given.push_back(sp.name);
  }
  for (const auto& f : s.free)
    if (!f.fraction_of.empty() &&
        !std::any_of(s.free.begin(), s.free.end(),
                     [&](const FreeParameter& g) { return g.name == f.fraction_of; }) &&
        !s.fixed.count(f.fraction_of))
      s.fixed[f.fraction_of] = mat.real(f.fraction_of);
  in.values.insert(in.values.begin(), mat);

  // The data.
  const Section dsec = root.child("data");
  const auto ditems = dsec.items();
  if (ditems.empty())
    throw InputError(dsec.where(), dsec.path(), "<empty list>", "no data", "a list of records");
  const std::filesystem::path base = std::filesystem::path(input.name()).parent_path();
  for (const Section& item : ditems) {
    const ParamValues v = item.read(data_param_table(), {"stages", "probes"});
    Selection sel;
    sel.stages = string_list(item, "stages");
    sel.probes = string_list(item, "probes");
    sel.p_min = v.real("p_min");
    sel.breakage_stop = v.real("breakage_stop");
    std::filesystem::path file = v.text("record");
    const std::string run = v.text("run");
    v.require(file.empty() != run.empty(), file.empty() ? "record" : "run",
              file.empty() ? "neither record nor run" : "both record and run",
              "a record file, or (in a study) a laboratory run by name");
    if (!run.empty()) {
      std::string allowed;
      for (const auto& [name, rec] : runs)
        allowed += (allowed.empty() ? "" : ", ") + name;
      const auto it = runs.find(run);
      v.require(it != runs.end(), "run",
                runs.empty() ? "run: names a study's laboratory run (clastic study only)"
                             : "no such laboratory run in the study",
                runs.empty() ? "record: FILE" : "one of: " + allowed);
      file = it->second;
    }
    if (file.is_relative() && !base.empty()) file = base / file;
    v.require(std::filesystem::exists(file), run.empty() ? "record" : "run", "no such file",
              "an existing record");
    v.require(!sel.stages.empty() || !sel.probes.empty(), "record", "no stages and no probes",
              "stages: [...] and/or probes: [...]");
    std::string kind;
    try {
      kind = RecordReader(file.string()).attribute("/", "kind");
    } catch (const Error&) {
      v.require(false, "record", "not a Clastic record", "a `clastic lab` or element-test record");
    }
    const SourceLocation where = v.where("record");
    v.require(kind == "lab" || kind == "element_test", "record", "a record of kind '" + kind + "'",
              "a record of kind lab or element_test");
    auto paths = kind == "lab" ? read_lab_record(file.string(), sel, where)
                               : read_element_test_record(file.string(), sel, where);
    for (auto& p : paths)
      s.paths.push_back(std::move(p));
    in.values.push_back(v);
  }

  // The staged estimate: reported, and the start of each free parameter the file gives no
  // value for (inside its bounds; a fraction's start from the staged values of both).
  in.staged = staged_estimate(s.paths);
  const auto staged_or = [&](const std::string& name) {
    const auto it = in.staged.values.find(name);
    return it != in.staged.values.end() && !mat.given(name) ? it->second : s.fixed.at(name);
  };
  std::map<std::string, double> start = s.fixed;
  for (const auto& f : s.free)
    if (f.fraction_of.empty()) start[f.name] = std::clamp(staged_or(f.name), f.lo, f.hi);
  for (const auto& f : s.free)
    if (!f.fraction_of.empty()) {
      const double ref =
          start.count(f.fraction_of) ? start.at(f.fraction_of) : s.fixed.at(f.fraction_of);
      start[f.name] = std::clamp(staged_or(f.name) / ref, f.lo, f.hi) * ref;
    }
  s.fixed = start;

  const auto optional = [&](const char* key, const ParamTable& t) {
    ParamValues v = root.has(key) ? root.child(key).read(t) : t.defaults();
    in.values.push_back(v);
    return v;
  };
  const ParamValues sc = optional("scales", scales_param_table());
  s.scales = {sc.real("e"), sc.real("eps_v"), sc.real("eps_q"),
              sc.real("p"), sc.real("q"),     sc.real("breakage")};
  const ParamValues fw = optional("forward", forward_param_table());
  s.forward.increments = static_cast<int>(fw.integer("increments"));
  s.forward.pc_ratio = fw.real("pc_ratio");
  const ParamValues op = optional("optimiser", optimiser_param_table());
  s.optimiser.starts = static_cast<int>(op.integer("starts"));
  s.optimiser.seed = static_cast<unsigned>(op.integer("seed"));
  s.optimiser.max_evaluations = static_cast<int>(op.integer("max_evaluations"));
  s.optimiser.tolerance = op.real("tolerance");
  s.optimiser.global_check = op.boolean("global_check");
  s.optimiser.profiles = op.boolean("profiles");
  s.optimiser.threads = static_cast<int>(op.integer("threads"));
  if (root.has("contours")) {
    const Section cs = root.child("contours");
    const ParamValues cv = cs.read(contours_param_table(), {"levels"});
    in.contour_basis = cv.text("basis") == "intact" ? BreakageBasis::Intact : BreakageBasis::Points;
    in.contour_levels = cs.reals("levels");
    for (double l : in.contour_levels)
      cv.require(l > 0 && l < 1, "basis", fmt::format("level {} outside (0, 1)", l),
                 "levels: fractions in (0, 1)");
    const bool probes = std::any_of(s.paths.begin(), s.paths.end(), [](const Path& p) {
      return p.control == Control::ProbeStress || p.control == Control::ProbeStrain;
    });
    cv.require(probes, "basis", "contours asked for but no probes in the data",
               "data with probes: [...]");
    in.values.push_back(cv);
  }
  return in;
}

void write_calibration_record(RecordWriter& w, const CalibrationInput& in, const FitResult& r) {
  for (const auto& v : in.values)
    w.parameters(v);
  const std::size_t k = r.names.size();
  w.write("fit/parameter_name", r.names);
  w.write("fit/estimate", r.estimate);
  w.write("fit/lower", r.lower);
  w.write("fit/upper", r.upper);
  w.write("fit/standard_error", r.standard_error);
  std::vector<double> corr, cov;
  for (std::size_t i = 0; i < k; ++i)
    for (std::size_t j = 0; j < k; ++j) {
      corr.push_back(r.correlation[i][j]);
      cov.push_back(r.correlation[i][j] * r.standard_error[i] * r.standard_error[j]);
    }
  w.write("fit/correlation", corr, k, k);
  w.write("fit/covariance", cov, k, k);
  w.write("fit/objective", std::vector<double>{r.objective});
  w.write("fit/warning", r.warnings);
  w.attribute("/fit", "model", in.setup.model);
  w.attribute("/fit", "residual_variance", r.residual_variance);
  w.attribute("/fit", "condition_number", r.condition_number);
  w.attribute("/fit", "n_residuals", std::int64_t(r.n_residuals));
  w.attribute("/fit", "evaluations", std::int64_t(r.evaluations));
  w.attribute("/fit", "starts_at_optimum", std::int64_t(r.starts_at_optimum));
  // The multi-start table (rows: starts; columns: the free parameters).
  std::vector<double> st, en, obj;
  std::vector<std::int64_t> ev;
  std::vector<std::string> method;
  for (const auto& s : r.starts) {
    st.insert(st.end(), s.start.begin(), s.start.end());
    en.insert(en.end(), s.end.begin(), s.end.end());
    obj.push_back(s.objective);
    ev.push_back(s.evaluations);
    method.push_back(s.method);
  }
  const std::size_t ns = r.starts.size();
  w.write("starts/start_value", st, ns, k);
  w.write("starts/theta", en, ns, k);
  w.write("starts/objective", obj);
  w.write("starts/evaluations", ev);
  w.write("starts/method", method);
  // The staged estimate.
  std::vector<std::string> sn;
  std::vector<double> sv;
  for (const auto& [name, v] : in.staged.values) {
    sn.push_back(name);
    sv.push_back(v);
  }
  w.write("staged/parameter_name", sn);
  w.write("staged/estimate", sv);
  for (const auto& [name, note] : in.staged.notes)
    w.attribute("/staged", "note_" + name, note);
  // Profiles of the objective along each free parameter.
  for (std::size_t i = 0; i < r.profiles.size() && i < k; ++i) {
    const std::string g = "profiles/" + r.names[i];
    w.write(g + "/estimate", r.profiles[i].value);
    w.write(g + "/objective", r.profiles[i].objective);
    w.attribute("/" + g, "bounded_below", r.profiles[i].bounded_below ? "true" : "false");
    w.attribute("/" + g, "bounded_above", r.profiles[i].bounded_above ? "true" : "false");
  }
  // Every path, observed and replayed at the optimum.
  for (std::size_t i = 0; i < r.paths.size() && i < in.setup.paths.size(); ++i) {
    const Path& p = in.setup.paths[i];
    const PathFit& f = r.paths[i];
    const std::string g = "paths/" + p.name;
    const auto rows = [&](const std::string& sub, const Rows& x) {
      w.write(g + "/" + sub + "/p", x.p);
      w.write(g + "/" + sub + "/q", x.q);
      w.write(g + "/" + sub + "/eps_a", x.eps_a);
      w.write(g + "/" + sub + "/eps_v", x.eps_v);
      w.write(g + "/" + sub + "/eps_q", x.eps_q);
      w.write(g + "/" + sub + "/e", x.e);
      w.write(g + "/" + sub + "/breakage", x.breakage);
    };
    rows("observed", p.rows);
    rows("model", f.replay.rows);
    w.attribute("/" + g, "control", control_name(p.control));
    w.attribute("/" + g, "source", p.source);
    w.attribute("/" + g, "dp", p.dp);
    w.attribute("/" + g, "dq", p.dq);
    w.attribute("/" + g, "weight", f.weight);
    w.attribute("/" + g, "objective", f.objective);
    w.attribute("/" + g, "reached", f.replay.reached);
    w.attribute("/" + g, "message", f.replay.message);
    for (const auto& [q, v] : f.rms)
      w.attribute("/" + g, "rms_" + q, v);
  }
}

std::vector<std::pair<double, double>>
model_yield_at_levels(const CalibrationInput& in, const FitResult& r, const ContourComparison& c) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::pair<double, double>> out(c.levels.size(), {nan, nan});
  if (in.setup.model != "breakage_cam_clay") return out;
  const auto it = in.setup.texts.find("breakage_law");
  if (it != in.setup.texts.end() && it->second == "none") return out;
  const auto& table = constitutive::material_model(in.setup.model).table();
  const auto get = [&](const char* k) {
    return r.values.count(k) ? r.values.at(k) : *table.find(k)->default_value;
  };
  const double B0 = get("B0"), pB = get("p_B"), nB = get("n_B"), M = get("M");
  const double My = r.values.count("M_yield") ? r.values.at("M_yield") : M;
  // The breakage at the branch point: the probes' start.
  double Bb = 0;
  for (const auto& p : in.setup.paths)
    if (p.control == Control::ProbeStress || p.control == Control::ProbeStrain) Bb = p.b0;
  for (std::size_t i = 0; i < c.levels.size(); ++i) {
    const double B =
        c.basis == BreakageBasis::Intact ? Bb + c.levels[i] * (1 - Bb) : Bb + c.levels[i];
    const double x = (B - B0) / (1 - B0); // B_ncl(pc) = B0 + (1 - B0)(1 - exp(-(pc/p_B)^n_B))
    if (x > 0 && x < 1) out[i] = {My, pB * std::pow(-std::log(1 - x), 1 / nB)};
  }
  return out;
}

void write_contours(RecordWriter& w, const CalibrationInput& in, const FitResult& r,
                    const ContourComparison& c) {
  std::vector<double> pc, pc_lo, pc_hi, m_sep, m_sep_lo, m_sep_hi, pc_sep, m_alg, pc_alg, m_model,
      pc_model;
  std::vector<std::int64_t> npts;
  for (std::size_t i = 0; i < c.levels.size(); ++i) {
    pc.push_back(c.shared.pc[i].value);
    pc_lo.push_back(c.shared.pc[i].lower);
    pc_hi.push_back(c.shared.pc[i].upper);
    m_sep.push_back(c.separate[i].M.value);
    m_sep_lo.push_back(c.separate[i].M.lower);
    m_sep_hi.push_back(c.separate[i].M.upper);
    pc_sep.push_back(c.separate[i].pc[0].value);
    m_alg.push_back(c.algebraic[i].valid ? c.algebraic[i].M : std::nan(""));
    pc_alg.push_back(c.algebraic[i].valid ? c.algebraic[i].pc : std::nan(""));
    npts.push_back(std::int64_t(c.points[i].size()));
  }
  for (const auto& [m, p] : model_yield_at_levels(in, r, c)) {
    m_model.push_back(m);
    pc_model.push_back(p);
  }
  const std::string g = "contours";
  w.write(g + "/breakage", c.levels);
  w.write(g + "/pc", pc);
  w.write(g + "/lower", pc_lo);
  w.write(g + "/upper", pc_hi);
  w.write(g + "/separate/estimate", m_sep);
  w.write(g + "/separate/lower", m_sep_lo);
  w.write(g + "/separate/upper", m_sep_hi);
  w.write(g + "/separate/pc", pc_sep);
  w.write(g + "/algebraic/estimate", m_alg);
  w.write(g + "/algebraic/pc", pc_alg);
  w.write(g + "/model/estimate", m_model);
  w.write(g + "/model/pc", pc_model);
  w.write(g + "/evaluations", npts);
  w.attribute("/" + g, "basis", basis_name(c.basis));
  w.attribute("/" + g, "shared_M", c.shared.M.value);
  w.attribute("/" + g, "shared_M_lower", c.shared.M.lower);
  w.attribute("/" + g, "shared_M_upper", c.shared.M.upper);
  w.attribute("/" + g, "aicc_shared", c.aicc_shared);
  w.attribute("/" + g, "aicc_separate", c.aicc_separate);
  w.attribute("/" + g, "p_value_f", c.p_value_f);
  w.attribute("/" + g, "preferred", c.shared_preferred ? "shared M" : "one M per level");
  w.attribute("/" + g, "note",
              "per level (breakage): pc, lower, upper of the shared-M ray fit; separate/: the "
              "ray fit of one (M = estimate, pc) per level; algebraic/: q^2 = M^2 p (pc - p) by "
              "linear least squares (biased); model/: the fitted model's (M_yield = estimate, pc) "
              "at the same breakage; evaluations: contour points per level");
}

std::string fitted_material_yaml(const CalibrationInput& in, const FitResult& r) {
  std::string out =
      fmt::format("# fitted by clastic calibrate (objective {:.6g}; docs/calibration.md)\n"
                  "material:\n  model: {}\n",
                  r.objective, in.setup.model);
  std::vector<std::string> keys = in.given;
  for (const auto& f : in.setup.free)
    if (std::find(keys.begin(), keys.end(), f.name) == keys.end()) keys.push_back(f.name);
  for (const auto& key : keys) {
    if (key == "model") continue;
    if (const auto t = in.setup.texts.find(key); t != in.setup.texts.end())
      out += fmt::format("  {}: {}\n", key, t->second);
    else if (const auto v = r.values.find(key); v != r.values.end())
      out += fmt::format("  {}: {:.17g}\n", key, v->second);
  }
  return out;
}

} // namespace clastic::calibration
