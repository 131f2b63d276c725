// Shared set-up of the MCC material-point tests: crushable-sand parameters at MPa pressures
// for each elasticity, and states on the yield surface with a full 3-D deviator.
#pragma once

#include "clastic/constitutive/breakage.hpp"
#include "clastic/constitutive/mcc.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace clastic::constitutive::testing {

inline const char* name_of(Elasticity e) {
  switch (e) {
  case Elasticity::ConstantPoisson:
    return "constant_poisson";
  case Elasticity::ConstantShear:
    return "constant_shear";
  case Elasticity::Hyperelastic:
    return "hyperelastic";
  }
  return "?";
}

/// M = 1.25 (phi_cs = 31 deg), lambda = 0.2, kappa = 0.04; moduli of the order of the MPa sand
/// (K = v p / kappa = 45 MPa at p = 1 MPa, v = 1.8).
inline MccParameters sand(Elasticity e) {
  MccParameters p;
  p.M = 1.25;
  p.lambda = 0.2;
  p.kappa = 0.04;
  p.elasticity = e;
  p.nu = 0.25;
  p.G = 2e7;
  p.g_ratio = 20;
  p.kappa_star = 0.04 / 1.8;
  p.p_ref = 1e5;
  p.p_floor = 1.0;
  p.pc_floor = 2.0;
  return p;
}

inline StepOptions tight(Integrator i = Integrator::Implicit) {
  StepOptions o;
  o.integrator = i;
  o.tolerance = i == Integrator::Implicit ? 1e-12 : 1e-8;
  return o;
}

/// Engineering strain (Voigt, engineering shear) that rotates with R: eps' = R eps R^T.
inline Vec6 rotate_strain(const Eigen::Matrix3d& R, const Vec6& e) {
  Eigen::Matrix3d E;
  E << e[0], e[5] / 2, e[4] / 2, e[5] / 2, e[1], e[3] / 2, e[4] / 2, e[3] / 2, e[2];
  const Eigen::Matrix3d Er = R * E * R.transpose();
  Vec6 o;
  o << Er(0, 0), Er(1, 1), Er(2, 2), 2 * Er(1, 2), 2 * Er(0, 2), 2 * Er(0, 1);
  return o;
}

/// Stress (tensor components) that rotates with R.
inline Vec6 rotate_stress(const Eigen::Matrix3d& R, const Vec6& s) {
  Eigen::Matrix3d S;
  S << s[0], s[5], s[4], s[5], s[1], s[3], s[4], s[3], s[2];
  const Eigen::Matrix3d Sr = R * S * R.transpose();
  Vec6 o;
  o << Sr(0, 0), Sr(1, 1), Sr(2, 2), Sr(1, 2), Sr(0, 2), Sr(0, 1);
  return o;
}

inline Eigen::Matrix3d random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0, 1);
  Eigen::Quaterniond qn(n(rng), n(rng), n(rng), n(rng));
  qn.normalize();
  return qn.toRotationMatrix();
}

/// A Cam Clay model under test: MCC itself, or breakage Cam Clay with a yield ellipse flatter
/// than the critical state (non-associated flow) or with compression lines straight in
/// ln e - ln p. The hard-case, random-state and tangent suites run for each.
struct Variant {
  const char* name = "mcc";
  double m_yield_factor = 0; ///< M_yield = factor * M; 0: associated (M_yield = M)
  Compression compression = Compression::VLnP;
  bool breakage = false;
};

inline const std::vector<Variant>& variants() {
  static const std::vector<Variant> v = {
      {"mcc", 0, Compression::VLnP, false},
      {"breakage_nonassociated", 0.8, Compression::VLnP, true},
      {"breakage_ln_e_ln_p", 0, Compression::LnELnP, true},
  };
  return v;
}

inline std::string variant_name(const ::testing::TestParamInfo<Variant>& i) {
  return i.param.name;
}

/// The variant's parameters on the base ones (lambda_e 0.15, kappa_e 0.03 for ln e - ln p: the
/// slopes of sand() at e ~ 0.8 made ln e slopes, e lambda_e ~ 0.12).
inline MccParameters with(const Variant& v, MccParameters p) {
  if (v.m_yield_factor > 0) p.M_yield = v.m_yield_factor * p.M;
  p.compression = v.compression;
  p.lambda_e = 0.15;
  p.kappa_e = 0.03;
  return p;
}

/// The ln e - ln p law has no Houlsby form (breakage.hpp).
inline bool supports(const Variant& v, Elasticity e) {
  return !(v.compression == Compression::LnELnP && e == Elasticity::Hyperelastic);
}

/// One step of the variant: mcc_step, or breakage_cam_clay_step with a Weibull breakage law at
/// the MPa scale of these tests (p_B 5 MPa).
inline StepResult step_of(const Variant& v, const MccParameters& par, const StepOptions& o,
                          const MaterialState& s, const Vec6& d) {
  if (!v.breakage) return mcc_step(par, o, s, d);
  BreakageCamClayParameters b;
  b.cam_clay = par;
  b.breakage = {true, 0.0, 5e6, 0.7};
  return breakage_cam_clay_step(b, o, s, d);
}

/// |f| / (M_yield pc)^2, the integrators' measure of the distance to the yield surface.
inline double f_rel(const MccParameters& par, const MaterialState& s) {
  const double M = yield_ratio(par);
  return mcc_yield(par, mean_stress(s.stress), deviator_q(s.stress), pc_of(s)) /
         (M * M * pc_of(s) * pc_of(s));
}

/// A normally consolidated state (p0 = 1 MPa, e0 = 0.8) sheared by a general 3-D strain path
/// until it yields: on the surface, with all six stress components non-zero.
inline MaterialState yielded_3d_state(const MccParameters& par, double ocr = 1.0,
                                      const Variant& var = Variant{}) {
  MaterialState s = mcc_isotropic_state(par, 1e6, ocr, 0.8);
  Vec6 d;
  d << 1.0e-4, -0.3e-4, 0.2e-4, 0.5e-4, -0.4e-4, 0.3e-4;
  StepOptions o = tight();
  for (int i = 0; i < 400; ++i) {
    const StepResult r = step_of(var, par, o, s, d);
    if (r.status != StepStatus::Ok) break;
    s = r.state;
    if (r.plastic && i > 20) break;
  }
  return s;
}

} // namespace clastic::constitutive::testing
