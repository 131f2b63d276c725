// The forward model (forward.hpp).
#include "clastic/calibration/forward.hpp"

#include "clastic/constitutive/element_test.hpp"

#include <algorithm>
#include <cmath>

namespace clastic::calibration {

using constitutive::ElementTestResult;
using constitutive::MaterialState;
using constitutive::Stage;
using constitutive::Target;
using constitutive::Vec6;

std::vector<double> control_variable(const Path& path, const Rows& rows) {
  std::vector<double> c(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    switch (path.control) {
    case Control::Isotropic:
      c[i] = rows.p[i];
      break;
    case Control::Oedometric:
    case Control::ProbeStrain:
      c[i] = rows.eps_a[i];
      break;
    case Control::ProbeStress:
      c[i] = path.dp * (rows.p[i] - path.p0) + path.dq * (rows.q[i] - path.q0);
      break;
    }
  }
  return c;
}

namespace {

int index_of(const constitutive::Material& m, const std::string& name) {
  const auto& iv = m.internals();
  for (std::size_t k = 0; k < iv.size(); ++k)
    if (iv[k].name == name) return static_cast<int>(k);
  return -1;
}

Stage stage_of(const Path& path, int n) {
  const double c_end = control_variable(path, path.rows).back();
  switch (path.control) {
  case Control::Isotropic:
    return constitutive::isotropic_stage(Target::P, c_end, n);
  case Control::Oedometric:
    return constitutive::oedometric_stage(Target::EpsA, c_end, n);
  case Control::ProbeStrain:
    if (std::abs(path.dp) < 1e-12 * std::abs(path.dq))
      return constitutive::constant_p_stage(Target::EpsA, c_end, n);
    return constitutive::stress_path_stage(path.dq / path.dp, Target::EpsA, c_end, n);
  case Control::ProbeStress:
    break;
  }
  // Stress control along (dp, dq) to the path length of the last row.
  const double p_end = path.p0 + path.dp * c_end, q_end = path.q0 + path.dq * c_end;
  if (std::abs(path.dp) < 1e-12 * std::abs(path.dq))
    return constitutive::constant_p_stage(Target::Q, q_end, n);
  if (std::abs(path.dq) < 1e-12 * std::abs(path.dp))
    return constitutive::isotropic_stage(Target::P, p_end, n);
  return std::abs(path.dq) >= std::abs(path.dp)
             ? constitutive::stress_path_stage(path.dq / path.dp, Target::Q, q_end, n)
             : constitutive::stress_path_stage(path.dq / path.dp, Target::P, p_end, n);
}

} // namespace

Replay replay(const constitutive::Material& material, const Path& path, const ForwardOptions& opt) {
  Replay out;
  // The start: the observed p, q and e; pc from the history; the observed breakage.
  const double pc0 = std::max(path.p0, opt.pc_ratio * path.p_max_before);
  MaterialState s0;
  try {
    if (std::abs(path.q0) <= 1e-9 * path.p0) {
      s0 = material.isotropic_state(path.p0, pc0, path.e0);
    } else {
      Vec6 s = Vec6::Zero();
      s << path.p0 + 2.0 / 3.0 * path.q0, path.p0 - path.q0 / 3.0, path.p0 - path.q0 / 3.0, 0, 0, 0;
      s0 = material.state_from_stress(s, 1.0, path.e0);
      const int ipc = index_of(material, "pc");
      if (ipc >= 0) s0.internal[std::size_t(ipc)] = std::max(s0.internal[std::size_t(ipc)], pc0);
    }
  } catch (const Error& e) {
    out.reached = 0;
    out.message = std::string("start state: ") + e.what();
  }
  const int ib = index_of(material, "breakage");
  if (ib >= 0 && out.message.empty()) s0.internal[std::size_t(ib)] = path.b0;

  ElementTestResult r;
  if (out.message.empty())
    r = constitutive::run_element_test(material, s0, {stage_of(path, opt.increments)},
                                       constitutive::DriverOptions{});
  else
    r.steps.push_back({});
  if (!r.completed() && out.message.empty())
    out.message = r.stages.empty() ? "no stage" : r.stages.back().message;

  // The model's rows as a curve over the control variable.
  Rows m;
  for (const auto& st : r.steps) {
    m.p.push_back(constitutive::mean_stress(st.sigma));
    const double q = st.sigma[0] - 0.5 * (st.sigma[1] + st.sigma[2]);
    m.q.push_back(q);
    m.eps_a.push_back(st.eps[0]);
    m.eps_v.push_back(st.eps[0] + st.eps[1] + st.eps[2]);
    m.eps_q.push_back(2.0 / 3.0 * (st.eps[0] - 0.5 * (st.eps[1] + st.eps[2])));
    m.e.push_back(st.v - 1.0);
    m.breakage.push_back(ib >= 0 ? st.internal[std::size_t(ib)] : 0.0);
  }
  const std::vector<double> cm = control_variable(path, m);
  const std::vector<double> co = control_variable(path, path.rows);
  const double c0 = co.front(), c_end = co.back();
  const double sign = c_end >= c0 ? 1.0 : -1.0;
  const double reach = sign * (cm.back() - c0);
  out.reached = out.message.empty()
                    ? 1.0
                    : std::clamp(reach / std::max(sign * (c_end - c0), 1e-300), 0.0, 1.0);
  const auto at = [&](const std::vector<double>& y, double x) {
    // cm runs monotonically from c0 in the direction `sign` (the driver advances the control).
    const double xs = sign * x;
    if (xs <= sign * cm.front()) return y.front();
    if (xs >= sign * cm.back()) return y.back();
    std::size_t lo = 0, hi = cm.size() - 1;
    while (hi - lo > 1) {
      const std::size_t mid = (lo + hi) / 2;
      (sign * cm[mid] <= xs ? lo : hi) = mid;
    }
    const double a = cm[lo], b = cm[hi];
    const double w = b != a ? (x - a) / (b - a) : 0.0;
    return y[lo] + w * (y[hi] - y[lo]);
  };
  for (double x : co) {
    out.rows.p.push_back(at(m.p, x));
    out.rows.q.push_back(at(m.q, x));
    out.rows.eps_a.push_back(at(m.eps_a, x));
    out.rows.eps_v.push_back(at(m.eps_v, x));
    out.rows.eps_q.push_back(at(m.eps_q, x));
    out.rows.e.push_back(at(m.e, x));
    out.rows.breakage.push_back(at(m.breakage, x));
  }
  return out;
}

} // namespace clastic::calibration
