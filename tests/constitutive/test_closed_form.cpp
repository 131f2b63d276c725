// The closed-form references checked on their own, by routes independent of the formulas they
// use: quadrature of the rate equations in another variable, the critical state line in
// v - ln p, the flow rule by finite differences, and the published range of MCC's K0.
#include "clastic/constitutive/closed_form.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace clastic::constitutive;
using namespace clastic::constitutive::closed_form;

namespace {

MccParameters sand() {
  MccParameters m;
  m.M = 1.25;
  m.lambda = 0.2;
  m.kappa = 0.02;
  m.elasticity = Elasticity::ConstantPoisson;
  m.nu = 0.25;
  return m;
}

double rel(double a, double b) {
  return std::abs(a - b) / std::abs(b);
}

} // namespace

TEST(ClosedFormQuadrature, IntegratesKnownIntegralsToRoundOff) {
  // int_0^1 exp(x) = e - 1; int_0^1 sqrt(x) = 2/3 (endpoint singularity of the derivative).
  EXPECT_LT(rel(integrate([](double x) { return std::exp(x); }, 0, 1), std::exp(1.0) - 1), 1e-14);
  EXPECT_LT(rel(integrate([](double x) { return std::sqrt(x); }, 0, 1, 1e-12), 2.0 / 3), 1e-11);
  EXPECT_EQ(integrate([](double) { return 0.0; }, 0, 1), 0.0);
}

class UndrainedOcr : public ::testing::TestWithParam<double> {};

TEST_P(UndrainedOcr, PlasticShearStrainEqualsQuadratureOfTheRateEquationInP) {
  // The closed form integrates d eps_q^p in eta by partial fractions; here the same rate
  // equation is integrated numerically in p instead:
  //   d eps_q^p = -kappa / (v0 p) 2 eta / (M^2 - eta^2) dp,  pc = pc0 (p0 / p)^(kappa/(l-k)).
  // Elasticity with constant G keeps the elastic part trivial (q / 3G), so the comparison is on
  // the plastic part. Agreement to 1e-9 (quadrature tolerance 1e-12).
  MccParameters m = sand();
  m.elasticity = Elasticity::ConstantShear;
  m.G = 2e8;
  const double ocr = GetParam(), p0 = 1e7, v0 = 1.8;
  const UndrainedTriaxial u(m, p0, ocr * p0, v0);
  const double r = m.kappa / (m.lambda - m.kappa);
  const auto eta_of_p = [&](double p) {
    const double pc = ocr * p0 * std::pow(p0 / p, r);
    return m.M * std::sqrt(std::max(pc / p - 1.0, 0.0));
  };
  for (double frac : {0.2, 0.5, 0.9, 0.99}) {
    const double eta = u.eta_yield() + frac * (m.M - u.eta_yield());
    const PathPoint pt = u.at_eta(eta);
    EXPECT_LT(rel(eta_of_p(pt.p), eta), 1e-12) << "p(eta) inverts eta(p)";
    const double plastic = integrate(
        [&](double p) {
          const double e = eta_of_p(p);
          return -m.kappa / (v0 * p) * 2 * e / (m.M * m.M - e * e);
        },
        p0, pt.p, 1e-12);
    EXPECT_LT(rel(pt.eps_q - pt.q / (3 * m.G), plastic), 1e-9) << "OCR " << ocr << " eta " << eta;
    EXPECT_DOUBLE_EQ(pt.u, p0 + pt.q / 3 - pt.p);
  }
}

TEST_P(UndrainedOcr, FailureStateLiesOnTheCriticalStateLineInVolumeAndStress) {
  // Independent route to p'_f: the critical state line v = Gamma - lambda ln p with
  // Gamma = N - (lambda - kappa) ln 2, the sample's v fixed (undrained) at the value of its
  // swelling line through (p0, v0). Closed form: p'_f = p0 (OCR / 2)^L.
  const MccParameters m = sand();
  const double ocr = GetParam(), p0 = 1e7, v0 = 1.8, pc0 = ocr * p0;
  const UndrainedTriaxial u(m, p0, pc0, v0);
  const double N = v0 + m.lambda * std::log(pc0) - m.kappa * std::log(pc0 / p0);
  const double Gamma = N - (m.lambda - m.kappa) * std::log(2.0);
  EXPECT_LT(rel(u.p_failure(), std::exp((Gamma - v0) / m.lambda)), 1e-12);
  EXPECT_DOUBLE_EQ(u.su(), 0.5 * m.M * u.p_failure());
  // The path approaches it: eta -> M.
  const PathPoint near = u.at_eta(u.dry_side() ? m.M * (1 + 1e-10) : m.M * (1 - 1e-10));
  EXPECT_LT(rel(near.p, u.p_failure()), 1e-9);
  EXPECT_LT(rel(near.q, u.q_failure()), 1e-9);
  // And every point is on its yield surface: q^2 = M^2 p (pc - p).
  for (double frac : {0.0, 0.3, 0.7}) {
    const PathPoint pt = u.at_eta(u.eta_yield() + frac * (m.M - u.eta_yield()));
    EXPECT_LT(std::abs(pt.q * pt.q - m.M * m.M * pt.p * (pt.pc - pt.p)),
              1e-12 * m.M * m.M * pt.pc * pt.pc);
  }
}

TEST_P(UndrainedOcr, ElasticShearStrainWithConstantNuMatchesQuadrature) {
  // eps_q^e = int dq / (3 G), 3 G = c v0 p / kappa, integrated numerically in eta against the
  // closed form kappa / (c v0) [eta_y + E(eta) - E(eta_y)].
  const MccParameters m = sand();
  const double ocr = GetParam(), p0 = 1e7, v0 = 1.8;
  const UndrainedTriaxial u(m, p0, ocr * p0, v0);
  MccParameters g = m; // same path with constant G: eps_q - q/(3G) is the plastic part alone
  g.elasticity = Elasticity::ConstantShear;
  g.G = 1e8;
  const UndrainedTriaxial ug(g, p0, ocr * p0, v0);
  const double c = 4.5 * (1 - 2 * m.nu) / (1 + m.nu);
  const double L = (m.lambda - m.kappa) / m.lambda;
  const auto p_of = [&](double eta) {
    return p0 * std::pow(ocr / (1 + eta * eta / (m.M * m.M)), L);
  };
  const double eta = u.eta_yield() + 0.8 * (m.M - u.eta_yield());
  // dq / d eta by central differences (truncation ~ h^2 = 1e-10, round-off ~ 1e-16 / h =
  // 1e-11): the quadrature is asked for 1e-9 and the comparison allows 1e-8.
  const double h = 1e-5;
  const double elastic_after_yield = integrate(
      [&](double e) {
        const double dq = ((e + h) * p_of(e + h) - (e - h) * p_of(e - h)) / (2 * h);
        return m.kappa * dq / (c * v0 * p_of(e));
      },
      u.eta_yield(), eta, 1e-9);
  const double elastic = m.kappa * u.eta_yield() / (c * v0) + elastic_after_yield;
  const PathPoint a = u.at_eta(eta), b = ug.at_eta(eta);
  EXPECT_LT(rel(a.eps_q - (b.eps_q - b.q / (3 * g.G)), elastic), 1e-8);
}

INSTANTIATE_TEST_SUITE_P(ClosedForm, UndrainedOcr, ::testing::Values(1.0, 1.5, 4.0));

TEST(ClosedFormDrained, IsotropicPathIsTheNormalCompressionAndSwellingLine) {
  const MccParameters m = sand();
  const double p0 = 1e7, v0 = 1.8;
  const DrainedStressPath load(m, p0, 0, p0, v0, 1, 0);
  EXPECT_EQ(load.t_yield(), 0.0);
  const PathPoint a = load.at(3 * p0);
  EXPECT_LT(rel(a.v, v0 - m.lambda * std::log(4.0)), 1e-14);
  EXPECT_EQ(a.eps_q, 0.0);
  const DrainedStressPath unload(m, p0, 0, p0, v0, -1, 0);
  EXPECT_GT(unload.t_yield(), 0.99 * p0); // never yields on the way to p = 0
  EXPECT_LT(rel(unload.at(0.5 * p0).v, v0 + m.kappa * std::log(2.0)), 1e-14);
}

TEST(ClosedFormDrained, FlowRuleHoldsAlongTheTriaxialPath) {
  // Finite differences of the closed form must obey normality: plastic strain increments in
  // the ratio d eps_v^p / d eps_q^p = (M^2 - eta^2) / (2 eta). Elastic parts from the elastic
  // law: v d eps_v^e = kappa dp / p, d eps_q^e = dq / (3 G).
  MccParameters m = sand();
  m.elasticity = Elasticity::ConstantShear;
  m.G = 3e8;
  const double p0 = 1e7, v0 = 1.8;
  const DrainedStressPath path(m, p0, 0, 1.5 * p0, v0, 1, 3);
  EXPECT_GT(path.t_yield(), 0.0);
  for (double frac : {0.3, 0.6, 0.9}) {
    const double t = path.t_yield() + frac * (path.t_critical() - path.t_yield());
    const double h = 1e-5 * t;
    const PathPoint a = path.at(t - h), b = path.at(t + h), c = path.at(t);
    const double dev_p = (b.eps_v - a.eps_v) - m.kappa / c.v * std::log(b.p / a.p);
    const double deq_p = (b.eps_q - a.eps_q) - (b.q - a.q) / (3 * m.G);
    const double eta = c.q / c.p;
    EXPECT_LT(rel(dev_p / deq_p, (m.M * m.M - eta * eta) / (2 * eta)), 1e-6) << frac;
  }
}

TEST(ClosedFormDrained, CriticalStateIsReachedOnTheCslInVolume) {
  // From normal consolidation, a drained path ends on the critical state line
  // v = Gamma - lambda ln p (the NCL shifted by (lambda - kappa) ln 2).
  const MccParameters m = sand();
  const double p0 = 1e7, v0 = 1.8;
  for (double k : {3.0, 1.5}) {
    const DrainedStressPath path(m, p0, 0, p0, v0, 1, k);
    const PathPoint c = path.at(path.t_critical() * (1 - 1e-12));
    const double N = v0 + m.lambda * std::log(p0);
    const double Gamma = N - (m.lambda - m.kappa) * std::log(2.0);
    EXPECT_LT(std::abs(c.v - (Gamma - m.lambda * std::log(c.p))), 1e-10) << k;
  }
  const DrainedStressPath cp(m, p0, 0, p0, v0, 0, 1); // constant p: t_cs = M p0
  EXPECT_DOUBLE_EQ(cp.t_critical(), m.M * p0);
}

TEST(ClosedFormK0, NormalCompressionK0IsInThePublishedRangeForM125) {
  // MCC's own K0 of normal compression (docs/element-test.md, "K0 of normal compression"):
  // 0.639 for M = 1.25, lambda 0.2, kappa 0.02, nu 0.25, held here between 0.62 and 0.65, above
  // the DEM's plateau of about 0.5 (seed paper section 4).
  const K0Solution k = k0_normal_compression(sand());
  EXPECT_GT(k.k0, 0.62);
  EXPECT_LT(k.k0, 0.65);
  EXPECT_DOUBLE_EQ(k.k0, (3 - k.eta) / (3 + 2 * k.eta));
}

TEST(ClosedFormK0, RootGivesNoLateralStrainFromTheModelsDefinitions) {
  // The range above holds with the elastic term of the root equation dropped (K0 0.631) or
  // doubled (0.647) as well as right (0.639); this check does not. At eta_K0 on the yield
  // surface f = q^2 + M^2 p (p - pc) (Roscoe and Burland 1968; Wood 1990, ch. 4) a stress step
  // at constant eta (dq = eta dp, so pc grows as p: dpc / pc = dp / p) strains the sample by
  //   elastic   d eps_v = dp / K, d eps_q = dq / (3 G), K = v p / kappa, G = 3 K (1 - 2 nu) / (2 (1
  //   + nu)); plastic   d eps_v = (lambda - kappa) / v * dpc / pc, d eps_q = d eps_v * (df/dq) /
  //   (df/dp)
  // (associated flow, the gradient by central differences: exact for the quadratic f), and
  // oedometric means no lateral strain: eps_v = eps_1, eps_q = 2/3 eps_1, the ratio 2/3.
  const MccParameters m = sand();
  const K0Solution k = k0_normal_compression(m);
  const double p = 1e5, q = k.eta * p, pc = p + q * q / (m.M * m.M * p), v = 2.0;
  const auto f = [&](double pp, double qq) { return qq * qq + m.M * m.M * pp * (pp - pc); };
  const double h = 1e-3 * p;
  const double fp = (f(p + h, q) - f(p - h, q)) / (2 * h);
  const double fq = (f(p, q + h) - f(p, q - h)) / (2 * h);
  const double K = v * p / m.kappa, G = 3 * K * (1 - 2 * m.nu) / (2 * (1 + m.nu));
  const double dp = 1e-3 * p, dq = k.eta * dp;
  const double dev = dp / K + (m.lambda - m.kappa) / v * dp / p;
  const double deq = dq / (3 * G) + (m.lambda - m.kappa) / v * dp / p * fq / fp;
  EXPECT_NEAR(deq / dev, 2.0 / 3.0, 1e-12) << "eta_K0 = " << k.eta;
}
