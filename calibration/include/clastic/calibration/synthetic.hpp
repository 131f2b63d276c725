// Synthetic observations (docs/calibration.md): the DEM laboratory protocol of the seed paper
// (isotropic loading, unloading to OCR 2, probes from the unloaded state) replayed by the forward
// model with known parameters, optionally with noise, and written in the DEM record layout (kind
// `lab`: z axial, natural strains from each path's start, e_macro, breakage) to be read back as a
// user's record. The tests' and `clastic bench calibrate`'s synthetic truths; a user can ask the
// same of a planned programme: which parameters would these paths pin?
#pragma once

#include "clastic/calibration/forward.hpp"
#include "clastic/core/record.hpp"

#include <cmath>
#include <map>
#include <random>
#include <string>
#include <vector>

namespace clastic::calibration::synthetic {

struct Probe {
  std::string name;
  double dp, dq;
  Control control;
  double extent; ///< path length (stress) or axial strain (strain)
};

/// Probes a..h of the seed paper's fan (directions in p-q; stress control where they do not
/// load axially, strain control elsewhere), from the 20 MPa state after 40 MPa.
inline std::vector<Probe> paper_probes() {
  return {{"a", 1, 0.5, Control::ProbeStrain, 0.04}, {"b", 1, 1, Control::ProbeStrain, 0.04},
          {"c", 1, 1.5, Control::ProbeStrain, 0.05}, {"d", 1, 2.5, Control::ProbeStrain, 0.06},
          {"e", 1, 3, Control::ProbeStrain, 0.08},   {"f", 0.5, 3, Control::ProbeStrain, 0.08},
          {"g", 0, 1, Control::ProbeStrain, 0.08},   {"h", -1, 1, Control::ProbeStress, 12e6}};
}

/// A path template: its control and the control values of its rows (n rows after the start).
inline Path template_path(const std::string& name, Control c, double dp, double dq, double p0,
                          double e0, double p_max, double b0, int n, double c_end) {
  Path t;
  t.name = name;
  t.control = c;
  const double len = std::hypot(dp, dq);
  t.dp = len > 0 ? dp / len : 0;
  t.dq = len > 0 ? dq / len : 0;
  t.p0 = p0;
  t.e0 = e0;
  t.b0 = b0;
  t.p_max_before = p_max;
  for (int i = 0; i <= n; ++i) {
    const double f = double(i) / n;
    t.rows.p.push_back(c == Control::Isotropic     ? p0 + f * (c_end - p0)
                       : c == Control::ProbeStress ? p0 + f * c_end * t.dp
                                                   : p0);
    t.rows.q.push_back(c == Control::ProbeStress ? f * c_end * t.dq : 0.0);
    t.rows.eps_a.push_back(c == Control::ProbeStrain || c == Control::Oedometric ? f * c_end : 0.0);
    t.rows.eps_v.push_back(0);
    t.rows.eps_q.push_back(0);
    t.rows.e.push_back(e0);
    t.rows.breakage.push_back(b0);
  }
  return t;
}

/// The template's rows replaced by the model's (the control column as prescribed).
inline Path observed(const constitutive::Material& m, Path t, const ForwardOptions& fo) {
  const Replay r = replay(m, t, fo);
  Rows rows = r.rows;
  if (t.control == Control::Isotropic) rows.p = t.rows.p;
  t.rows = rows;
  t.p0 = rows.p.front();
  t.e0 = rows.e.front();
  t.b0 = rows.breakage.front();
  return t;
}

/// Multiplies every measured quantity but the control by (1 + noise N(0, 1)).
inline void add_noise(Path& p, double noise, std::mt19937& rng) {
  std::normal_distribution<double> n(0, 1);
  const auto mul = [&](std::vector<double>& v) {
    for (std::size_t i = 1; i < v.size(); ++i)
      v[i] *= 1 + noise * n(rng);
  };
  mul(p.rows.e);
  mul(p.rows.eps_v);
  mul(p.rows.eps_q);
  if (p.control != Control::ProbeStress) {
    mul(p.rows.q);
  }
  mul(p.rows.breakage);
}

/// Writes paths as a `lab` record: `load` and `unload` as the main series' stages, the rest as
/// probes; z axial (eps_1), e_macro, natural strains (each probe's from its branch point).
inline void write_lab_record(const std::string& file, const Path& load, const Path& unload,
                             const std::vector<Path>& probes, const std::vector<Probe>& spec) {
  RecordWriter w(file, "lab");
  std::vector<double> p, q, e1, ev, eq, e, b, stage;
  const auto add = [&](const Path& path, double st, std::size_t from, double ev0, double ea0) {
    for (std::size_t i = from; i < path.rows.size(); ++i) {
      p.push_back(path.rows.p[i]);
      q.push_back(path.rows.q[i]);
      e1.push_back(ea0 + path.rows.eps_a[i]);
      ev.push_back(ev0 + path.rows.eps_v[i]);
      eq.push_back(path.rows.eps_q[i]);
      e.push_back(path.rows.e[i]);
      b.push_back(path.rows.breakage[i]);
      stage.push_back(st);
    }
  };
  add(load, 0, 0, 0, 0);
  const double ev_end = ev.back(), ea_end = e1.back();
  const double last_load = double(p.size() - 1);
  add(unload, 1, 1, ev_end, ea_end);
  w.write("series/p", p);
  w.write("series/q", q);
  w.write("series/eps_1", e1);
  w.write("series/eps_v", ev);
  w.write("series/eps_q", eq);
  w.write("series/e_macro", e);
  w.write("series/breakage", b);
  w.write("series/stage", stage);
  w.write("stages/stage_type", std::vector<std::string>{"isotropic", "isotropic"});
  w.write("stages/stage_name", std::vector<std::string>{"load", "unload"});
  w.write("stages/first_row", std::vector<double>{0, last_load + 1});
  w.write("stages/last_row", std::vector<double>{last_load, double(p.size() - 1)});
  for (std::size_t k = 0; k < probes.size(); ++k) {
    const Path& pr = probes[k];
    const std::string g = "probes/" + pr.name;
    w.write(g + "/series/p", pr.rows.p);
    w.write(g + "/series/q", pr.rows.q);
    w.write(g + "/series/eps_1", pr.rows.eps_a);
    w.write(g + "/series/eps_v", pr.rows.eps_v);
    w.write(g + "/series/eps_q", pr.rows.eps_q);
    w.write(g + "/series/e_macro", pr.rows.e);
    w.write(g + "/series/breakage", pr.rows.breakage);
    w.attribute("/" + g, "dp", spec[k].dp);
    w.attribute("/" + g, "dq", spec[k].dq);
    w.attribute("/" + g, "control", spec[k].control == Control::ProbeStrain ? "strain" : "stress");
  }
  w.commit();
}

} // namespace clastic::calibration::synthetic
