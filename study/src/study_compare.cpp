// The study's comparison (docs/study.md): every DEM path of every laboratory run beside each
// fitted model's element test (the calibration's forward model, calibration/forward.hpp) and
// the deal.II specimen where one was run, with the error table, in the study record.
#include "clastic/study/study.hpp"

#include "clastic/calibration/forward.hpp"
#include "clastic/calibration/io.hpp"
#include "clastic/calibration/observations.hpp"
#include "clastic/constitutive/model.hpp"
#include "clastic/core/error.hpp"
#include "clastic/core/input.hpp"
#include "clastic/core/record.hpp"
#include "clastic/core/version.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace clastic::study {

namespace fs = std::filesystem;
using calibration::Control;
using calibration::Path;
using calibration::Rows;

bool rebase(Path& path, double p_min) {
  Rows& r = path.rows;
  std::size_t k = 0;
  while (k < r.size() && !(r.p[k] >= p_min))
    ++k;
  if (k + 1 >= r.size()) return false;
  if (k == 0) return true;
  double pmax = path.p_max_before;
  for (std::size_t j = 0; j < k; ++j)
    pmax = std::max(pmax, r.p[j]);
  const double a = r.eps_a[k], v = r.eps_v[k], q = r.eps_q[k];
  const auto cut = [k](std::vector<double>& x) {
    x.erase(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(k));
  };
  for (auto* x : {&r.p, &r.q, &r.eps_a, &r.eps_v, &r.eps_q, &r.e, &r.breakage})
    cut(*x);
  for (std::size_t j = 0; j < r.size(); ++j) {
    r.eps_a[j] -= a;
    r.eps_v[j] -= v;
    r.eps_q[j] -= q;
  }
  path.p0 = r.p[0];
  path.q0 = r.q[0];
  path.e0 = r.e[0];
  path.b0 = r.breakage[0];
  path.p_max_before = std::max(pmax, r.p[0]);
  return true;
}

namespace {

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Every path of a lab record: its isotropic and oedometer stages and its probes, each from its
/// first row at p_min or above (rebase); paths that never reach p_min are left out.
std::vector<Path> all_paths(const std::string& record, double p_min) {
  const RecordReader r(record);
  calibration::Selection sel;
  if (r.has("stages/stage_name")) {
    const auto names = r.strings("stages/stage_name");
    const auto types = r.strings("stages/stage_type");
    for (std::size_t k = 0; k < names.size() && k < types.size(); ++k)
      if (types[k] == "isotropic" || types[k] == "oedometer") sel.stages.push_back(names[k]);
  }
  if (r.has("probes")) sel.probes = r.list("probes");
  if (sel.stages.empty() && sel.probes.empty()) return {};
  std::vector<Path> out;
  for (Path& p : calibration::read_lab_record(record, sel, {record, 0, 0}))
    if (rebase(p, p_min)) out.push_back(std::move(p));
  return out;
}

/// The fitted material of a calibration stage and its forward options.
struct Fitted {
  constitutive::MaterialPtr material;
  calibration::ForwardOptions forward;
  bool breakage = false;
};

Fitted fitted(const fs::path& dir, const std::string& study_file, int increments) {
  Fitted f;
  const auto mat =
      InputFile::parse(read_text(dir / "material.yaml"), (dir / "material.yaml").string());
  const ParamValues v = constitutive::read_material(mat->root().child("material"));
  f.material = constitutive::build_material(v);
  for (const auto& iv : f.material->internals())
    if (iv.name == "breakage") f.breakage = true;
  const auto in = InputFile::parse(read_text(dir / "input.yaml"), study_file);
  const Section root = in->root();
  const ParamValues fw = root.has("forward")
                             ? root.child("forward").read(calibration::forward_param_table())
                             : calibration::forward_param_table().defaults();
  f.forward.pc_ratio = fw.real("pc_ratio");
  f.forward.increments = increments;
  return f;
}

const char* kQuantities[] = {"p", "q", "eps_a", "eps_v", "eps_q", "e", "breakage"};

const std::vector<double>& column(const Rows& r, const std::string& q) {
  if (q == "p") return r.p;
  if (q == "q") return r.q;
  if (q == "eps_a") return r.eps_a;
  if (q == "eps_v") return r.eps_v;
  if (q == "eps_q") return r.eps_q;
  if (q == "e") return r.e;
  return r.breakage;
}

void write_rows(RecordWriter& w, const std::string& g, const Rows& x) {
  for (const char* q : kQuantities)
    w.write(g + "/" + q, column(x, q));
}

/// Linear interpolation of y(x) at xs (x increasing or decreasing; outside: NaN).
std::vector<double> interpolate(const std::vector<double>& x, const std::vector<double>& y,
                                const std::vector<double>& xs) {
  std::vector<double> out;
  const bool up = x.size() < 2 || x.back() >= x.front();
  for (double t : xs) {
    double v = std::nan("");
    for (std::size_t k = 0; k + 1 < x.size(); ++k) {
      const double a = x[k], b = x[k + 1];
      const bool inside = up ? (t >= a && t <= b) : (t <= a && t >= b);
      if (inside && a != b) {
        const double s = (t - a) / (b - a);
        v = y[k] + s * (y[k + 1] - y[k]);
        break;
      }
      if (inside) {
        v = y[k];
        break;
      }
    }
    if (std::isnan(v) && !x.empty() && t == x.front()) v = y.front();
    out.push_back(v);
  }
  return out;
}

/// The FE specimen's volume averages at the DEM path's rows (matched on eps_a).
Rows specimen_rows(const std::string& record, const Path& path) {
  const RecordReader r(record);
  const auto sigma = r.reals("series/sigma");
  const auto eps = r.reals("series/eps");
  const auto v = r.reals("series/v");
  const std::size_t n = v.size();
  std::vector<double> ea, ev, eq, p, q, e, b;
  const bool has_b = r.has("series/breakage");
  const auto br = has_b ? r.reals("series/breakage") : std::vector<double>(n, std::nan(""));
  // Voigt xx yy zz ...; compression positive; y axial (the DEM's z), x radial, z hoop.
  for (std::size_t k = 0; k < n; ++k) {
    const double* s = &sigma[6 * k];
    const double* d = &eps[6 * k];
    p.push_back((s[0] + s[1] + s[2]) / 3);
    q.push_back(s[1] - 0.5 * (s[0] + s[2]));
    ea.push_back(d[1]);
    ev.push_back(d[0] + d[1] + d[2]);
    eq.push_back(2.0 / 3.0 * (d[1] - 0.5 * (d[0] + d[2])));
    e.push_back(v[k] - 1);
    b.push_back(br[k]);
  }
  const auto& xs = path.rows.eps_a;
  Rows out;
  out.p = interpolate(ea, p, xs);
  out.q = interpolate(ea, q, xs);
  out.eps_a = interpolate(ea, ea, xs);
  out.eps_v = interpolate(ea, ev, xs);
  out.eps_q = interpolate(ea, eq, xs);
  out.e = interpolate(ea, e, xs);
  out.breakage = interpolate(ea, b, xs);
  return out;
}

struct ErrorRow {
  std::string run, path, model, quantity;
  double rms, max_abs;
};

void add_errors(std::vector<ErrorRow>& rows, const std::string& run, const Path& path,
                const std::string& model, const Rows& m, bool breakage) {
  for (const char* q : kQuantities) {
    if (std::string(q) == "breakage" && !breakage) continue;
    const auto& a = column(m, q);
    const auto& o = column(path.rows, q);
    double ss = 0, mx = 0;
    std::size_t cnt = 0;
    for (std::size_t k = 1; k < a.size() && k < o.size(); ++k)
      if (std::isfinite(a[k]) && std::isfinite(o[k])) {
        const double d = a[k] - o[k];
        ss += d * d;
        mx = std::max(mx, std::abs(d));
        ++cnt;
      }
    if (cnt == 0) continue;
    rows.push_back({run, path.name, model, q, std::sqrt(ss / double(cnt)), mx});
  }
}

const Stage* find(const StudySpec& spec, StageKind kind, const std::string& name, std::size_t* at) {
  for (std::size_t i = 0; i < spec.stages.size(); ++i)
    if (spec.stages[i].kind == kind && spec.stages[i].name == name) {
      if (at) *at = i;
      return &spec.stages[i];
    }
  return nullptr;
}

} // namespace

std::string specimen_input(const Stage& st, const std::string& lab_record,
                           const std::string& material_yaml, const std::string& fit_input,
                           const std::string& study_file, int increments, double p_min) {
  calibration::Selection sel;
  {
    const RecordReader r(lab_record);
    const auto have = r.has("probes") ? r.list("probes") : std::vector<std::string>{};
    if (std::find(have.begin(), have.end(), st.path) != have.end())
      sel.probes = {st.path};
    else
      sel.stages = {st.path};
  }
  const SourceLocation where{study_file, 0, 0};
  auto paths = calibration::read_lab_record(lab_record, sel, where);
  Path& path = paths.at(0);
  if (!rebase(path, p_min))
    throw InputError(where, "comparison.specimen.paths", st.run + "/" + st.path,
                     fmt::format("the path never reaches p_min = {:g} Pa", p_min),
                     "a path above comparison.element_test.p_min");
  const auto in = InputFile::parse(fit_input, study_file);
  const Section root = in->root();
  const double pc_ratio =
      root.has("forward")
          ? root.child("forward").read(calibration::forward_param_table()).real("pc_ratio")
          : calibration::forward_param_table().defaults().real("pc_ratio");
  const double ocr = std::max(1.0, pc_ratio * path.p_max_before / path.p0);
  const double ea = path.rows.eps_a.back();
  if (path.control == Control::Isotropic || !(std::abs(ea) > 0))
    throw InputError(where, "comparison.specimen.paths", st.run + "/" + st.path,
                     path.control == Control::Isotropic
                         ? "an isotropic stage (the element test compares it)"
                         : "a path without axial strain",
                     "probes of a fan or oedometer stages");
  std::string out =
      fmt::format("# the deal.II specimen of clastic study on {}/{} with fit {} (docs/study.md)\n"
                  "mesh: {{dim: 2, axisymmetric: true, degree: 2, nx: 1, ny: 1}}\n",
                  st.run, st.path, st.fit);
  std::istringstream mat(material_yaml);
  for (std::string l; std::getline(mat, l);)
    if (!l.empty() && l[0] != '#') out += l + "\n";
  const double load_step = 1.0 / increments; // of the load factor (pseudo-time)
  out += fmt::format(
      "integrator: {{scheme: implicit}}\n"
      "initial_stress: {{kind: isotropic, p0: {:.17g}, ocr: {:.17g}, e0: {:.17g}}}\n"
      "loading: {{load_factor_end: 1, load_step: {:.17g}, load_step_max: {:.17g}, growth: 1}}\n"
      "output: {{directory: ., basename: specimen, monitor_face: y1}}\n"
      "boundary:\n"
      "  - {{face: x0, kind: displacement, component: x}}\n"
      "  - {{face: y0, kind: displacement, component: y}}\n"
      "  - {{face: y1, kind: displacement, component: y, rate: {:.17g}}}\n",
      path.p0, ocr, path.e0, load_step, load_step, -ea);
  if (path.control == Control::Oedometric)
    out += "  - {face: x1, kind: displacement, component: x}\n";
  else if (std::abs(path.dp) < 1e-12)
    out += fmt::format("controls:\n  - {{faces: [x1], hold: p, pressure0: {:.17g}}}\n", path.p0);
  else
    out += fmt::format("controls:\n  - {{faces: [x1], hold: path, slope: {:.17g}, axial: y, "
                       "pressure0: {:.17g}}}\n",
                       path.dq / path.dp, path.p0);
  return out;
}

void write_comparison(const StudySpec& spec, const std::vector<std::string>& dirs,
                      const std::vector<StageOutcome>& outcomes, const std::string& out_dir,
                      const InputFile& input, const std::string& command_line) {
  const fs::path out(out_dir);
  RecordWriter w((out / "study.h5").string(), "study");
  w.provenance(&input, command_line);
  w.attribute("/", "name", spec.name);

  // The stages and their costs.
  std::vector<std::string> id, kind, status, key, record, folder;
  std::vector<double> wall, cpu;
  for (std::size_t i = 0; i < spec.stages.size(); ++i) {
    id.push_back(spec.stages[i].id());
    kind.push_back(kind_name(spec.stages[i].kind));
    status.push_back(outcomes[i].status);
    key.push_back(spec.stages[i].key);
    record.push_back(outcomes[i].record);
    folder.push_back(outcomes[i].dir);
    wall.push_back(outcomes[i].wall_seconds);
    cpu.push_back(outcomes[i].cpu_seconds);
  }
  w.write("stages/stage_name", id);
  w.write("stages/stage_kind", kind);
  w.write("stages/status", status);
  w.write("stages/key", key);
  w.write("stages/record", record);
  w.write("stages/folder", folder);
  w.write("stages/wall_time", wall);
  w.write("stages/cpu_time", cpu);

  // The fits.
  std::map<std::string, Fitted> fits;
  for (const auto& fit : spec.fits) {
    std::size_t i = 0;
    find(spec, StageKind::Calibrate, fit, &i);
    const fs::path dir = dirs[i];
    fits[fit] = fitted(dir, spec.file, spec.increments);
    const RecordReader r((dir / "calibration.h5").string());
    const std::string g = "fits/" + fit;
    w.write(g + "/parameter_name", r.strings("fit/parameter_name"));
    for (const char* d : {"estimate", "lower", "upper", "standard_error"})
      w.write(g + "/" + d, r.reals(std::string("fit/") + d));
    const auto corr = r.reals("fit/correlation");
    const auto k = static_cast<std::size_t>(std::lround(std::sqrt(double(corr.size()))));
    w.write(g + "/correlation", corr, k, k);
    w.write(g + "/objective", r.reals("fit/objective"));
    w.attribute("/" + g, "model", fits[fit].material->model());
    w.attribute("/" + g, "record", outcomes[i].record);
  }

  // The laboratory runs and their records (relative to the study folder when inside it).
  std::vector<std::string> run_names, run_files;
  for (const auto& run : spec.lab_runs) {
    std::size_t li = 0;
    run_names.push_back(run);
    if (spec.run_records.count(run))
      run_files.push_back(spec.run_records.at(run));
    else if (find(spec, StageKind::Lab, run, &li))
      run_files.push_back(outcomes[li].record);
  }
  w.write("runs/run", run_names);
  w.write("runs/record", run_files);

  // Every path, with every fit's element test and the specimens.
  std::vector<ErrorRow> errors;
  for (const auto& run : spec.lab_runs) {
    std::size_t li = 0;
    const bool given = spec.run_records.count(run) > 0;
    if (!given) find(spec, StageKind::Lab, run, &li);
    const std::string rec = given ? spec.run_records.at(run) : (out / outcomes[li].record).string();
    for (const Path& path : all_paths(rec, spec.p_min)) {
      const std::string g = "compare/" + run + "/" + path.name;
      write_rows(w, g + "/observed", path.rows);
      w.attribute("/" + g, "control", calibration::control_name(path.control));
      w.attribute("/" + g, "dp", path.dp);
      w.attribute("/" + g, "dq", path.dq);
      for (const auto& fit : spec.fits) {
        const Fitted& f = fits.at(fit);
        calibration::Replay rp = calibration::replay(*f.material, path, f.forward);
        if (!f.breakage) // the model carries no breakage: none is drawn or compared
          std::fill(rp.rows.breakage.begin(), rp.rows.breakage.end(), std::nan(""));
        write_rows(w, g + "/" + fit, rp.rows);
        w.attribute("/" + g + "/" + fit, "reached", rp.reached);
        w.attribute("/" + g + "/" + fit, "message", rp.message);
        add_errors(errors, run, path, fit, rp.rows, f.breakage);
        std::size_t si = 0;
        if (find(spec, StageKind::Specimen, run + "-" + path.name + "-" + fit, &si)) {
          const std::string srec = (out / outcomes[si].record).string();
          const Rows sr = specimen_rows(srec, path);
          write_rows(w, g + "/fem_" + fit, sr);
          w.attribute("/" + g + "/fem_" + fit, "record", outcomes[si].record);
          add_errors(errors, run, path, "fem_" + fit, sr, f.breakage);
        }
      }
    }
  }
  std::vector<std::string> er, ep, em, eq;
  std::vector<double> erms, emax;
  for (const auto& e : errors) {
    er.push_back(e.run);
    ep.push_back(e.path);
    em.push_back(e.model);
    eq.push_back(e.quantity);
    erms.push_back(e.rms);
    emax.push_back(e.max_abs);
  }
  w.write("errors/run", er);
  w.write("errors/path", ep);
  w.write("errors/model", em);
  w.write("errors/quantity", eq);
  w.write("errors/rms", erms);
  w.write("errors/max_abs", emax);

  // The boundary-value problems.
  for (std::size_t i = 0; i < spec.stages.size(); ++i)
    if (spec.stages[i].kind == StageKind::Fem) {
      const std::string g = "/fem/" + spec.stages[i].name;
      w.write("fem/" + spec.stages[i].name + "/record",
              std::vector<std::string>{outcomes[i].record});
      w.attribute(g, "record", outcomes[i].record);
      w.attribute(g, "vtu", fs::path(outcomes[i].record).parent_path().string());
      w.attribute(g, "fit", spec.stages[i].fit);
    }
  w.commit();
}

} // namespace clastic::study
