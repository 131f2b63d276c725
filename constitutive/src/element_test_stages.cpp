// The stage kinds of the element-test driver as sets of six conditions (element_test.hpp).
// Axis x (Voigt 0) is axial, y and z lateral; every principal-axis stage holds the three shear
// strains at their start values.
#include "clastic/constitutive/element_test.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <initializer_list>
#include <stdexcept>

namespace clastic::constitutive {

namespace {

Vec6 unit(int i) {
  Vec6 e = Vec6::Zero();
  e[i] = 1;
  return e;
}
Vec6 vec(std::initializer_list<double> x) {
  Vec6 v = Vec6::Zero();
  int i = 0;
  for (double d : x)
    v[i++] = d;
  return v;
}

// p = (s_x + s_y + s_z) / 3, q = s_x - (s_y + s_z) / 2, eps_q = 2/3 (e_x - (e_y + e_z) / 2).
const Vec6 w_p = vec({1.0 / 3, 1.0 / 3, 1.0 / 3});
const Vec6 w_q = vec({1.0, -0.5, -0.5});
const Vec6 w_vol = vec({1.0, 1.0, 1.0});
const Vec6 w_epsq = vec({2.0 / 3, -1.0 / 3, -1.0 / 3});

Condition on_stress(const Vec6& a) {
  Condition c;
  c.a = a;
  return c;
}
Condition on_strain(const Vec6& b) {
  Condition c;
  c.b = b;
  return c;
}

Condition driving(Target t, double value) {
  Condition c;
  switch (t) {
  case Target::P:
    c.a = w_p;
    break;
  case Target::Q:
    c.a = w_q;
    break;
  case Target::SigmaA:
    c.a = unit(0);
    break;
  case Target::Eta:
    c.eta = true;
    break;
  case Target::EpsA:
    c.b = unit(0);
    break;
  case Target::EpsV:
    c.b = w_vol;
    break;
  case Target::EpsQ:
    c.b = w_epsq;
    break;
  }
  c.value = value;
  c.absolute = t == Target::P || t == Target::Q || t == Target::Eta || t == Target::SigmaA;
  return c;
}

Stage principal(StageKind kind, const char* name, Condition c0, Condition c1, Target until,
                double value, int increments, std::initializer_list<Target> allowed) {
  if (std::find(allowed.begin(), allowed.end(), until) == allowed.end()) {
    std::string list;
    for (Target t : allowed)
      list += (list.empty() ? "" : ", ") + std::string(target_name(t));
    throw std::invalid_argument(
        fmt::format("{} stage: cannot drive to {}; allowed: {}", name, target_name(until), list));
  }
  if (increments < 1) throw std::invalid_argument("stage: increments must be >= 1");
  Stage s;
  s.kind = kind;
  s.name = name;
  const bool abs = driving(until, 0).absolute;
  s.goal = fmt::format("{} {} {}", target_name(until), abs ? "=" : "change", value);
  s.conditions = {
      c0, c1, driving(until, value), on_strain(unit(3)), on_strain(unit(4)), on_strain(unit(5))};
  s.increments = increments;
  return s;
}

} // namespace

const char* target_name(Target t) {
  switch (t) {
  case Target::P:
    return "p";
  case Target::Q:
    return "q";
  case Target::Eta:
    return "eta";
  case Target::SigmaA:
    return "sigma_a";
  case Target::EpsA:
    return "eps_a";
  case Target::EpsV:
    return "eps_v";
  case Target::EpsQ:
    return "eps_q";
  }
  return "?";
}

Stage isotropic_stage(Target until, double value, int increments) {
  // Equal increments of the three normal stresses: s_x - s_y and s_x - s_z held.
  return principal(StageKind::Isotropic, "isotropic", on_stress(unit(0) - unit(1)),
                   on_stress(unit(0) - unit(2)), until, value, increments,
                   {Target::P, Target::EpsV});
}

Stage oedometric_stage(Target until, double value, int increments) {
  // One-dimensional compression: no lateral strain.
  return principal(StageKind::Oedometric, "oedometric", on_strain(unit(1)), on_strain(unit(2)),
                   until, value, increments, {Target::EpsA, Target::P, Target::Q, Target::SigmaA});
}

Stage drained_triaxial_stage(Target until, double value, int increments) {
  // Constant cell pressure: the lateral effective stresses are held (drained: u = 0).
  return principal(StageKind::DrainedTriaxial, "drained_triaxial", on_stress(unit(1)),
                   on_stress(unit(2)), until, value, increments,
                   {Target::EpsA, Target::EpsQ, Target::EpsV, Target::P, Target::Q, Target::Eta,
                    Target::SigmaA});
}

Stage undrained_triaxial_stage(Target until, double value, int increments) {
  // No volume change; the total lateral stress is the constant cell pressure, so both lateral
  // effective stresses change by -du alike: s_y - s_z held.
  Stage s =
      principal(StageKind::UndrainedTriaxial, "undrained_triaxial", on_strain(w_vol),
                on_stress(unit(1) - unit(2)), until, value, increments,
                {Target::EpsA, Target::EpsQ, Target::P, Target::Q, Target::Eta, Target::SigmaA});
  s.undrained = true;
  return s;
}

Stage constant_p_stage(Target until, double value, int increments) {
  return principal(StageKind::ConstantP, "constant_p", on_stress(w_p), on_stress(unit(1) - unit(2)),
                   until, value, increments, {Target::EpsQ, Target::EpsA, Target::Q, Target::Eta});
}

Stage stress_path_stage(double slope, Target until, double value, int increments) {
  // dq - k dp = 0: a straight line in p-q from the current state.
  Stage s =
      principal(StageKind::StressPath, "stress_path", on_stress(w_q - slope * w_p),
                on_stress(unit(1) - unit(2)), until, value, increments,
                {Target::P, Target::Q, Target::Eta, Target::EpsQ, Target::EpsV, Target::EpsA});
  s.goal += fmt::format(" along dq/dp = {}", slope);
  return s;
}

Stage mixed_stage(const std::vector<bool>& stress_controlled, const std::vector<double>& change,
                  int increments) {
  const std::size_t n = stress_controlled.size();
  if ((n != 3 && n != 6) || change.size() != n)
    throw std::invalid_argument("mixed stage: need 3 (principal) or 6 (tensor) controls");
  if (increments < 1) throw std::invalid_argument("stage: increments must be >= 1");
  Stage s;
  s.kind = StageKind::Mixed;
  s.name = "mixed";
  static const char* comp[] = {"xx", "yy", "zz", "yz", "xz", "xy"};
  for (std::size_t i = 0; i < 6; ++i) {
    Condition c = i < n && stress_controlled[i] ? on_stress(unit(int(i))) : on_strain(unit(int(i)));
    c.value = i < n ? change[i] : 0.0;
    s.conditions[i] = c;
    if (i < n)
      s.goal += fmt::format("{}{} {} change {}", s.goal.empty() ? "" : ", ",
                            stress_controlled[i] ? "sigma" : "eps", comp[i], change[i]);
  }
  s.increments = increments;
  return s;
}

Stage simple_shear_stage(double gamma, bool constant_normal_stress, int increments) {
  if (increments < 1) throw std::invalid_argument("stage: increments must be >= 1");
  Stage s;
  s.kind = StageKind::SimpleShear;
  s.name = "simple_shear";
  s.goal = fmt::format("gamma_xy change {} at constant {}", gamma,
                       constant_normal_stress ? "normal stress" : "height");
  s.conditions = {constant_normal_stress ? on_stress(unit(0)) : on_strain(unit(0)),
                  on_strain(unit(1)),
                  on_strain(unit(2)),
                  on_strain(unit(3)),
                  on_strain(unit(4)),
                  on_strain(unit(5))};
  s.conditions[5].value = gamma;
  s.increments = increments;
  return s;
}

} // namespace clastic::constitutive
