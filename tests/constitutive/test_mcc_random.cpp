// Thousands of random trial states: random stresses (inside, on and outside the surface),
// pc, v and strain increments from 1e-8 to 1e-1, for both integrators and each elasticity.
// Every result has a valid status; an Ok result is finite, carries p >= p_floor, lies on or
// inside the surface, and a Cut or Failed result says why. An admissible start (one that
// mcc_state_from_stress accepts) is never Failed.
#include "test_mcc_common.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>

using namespace clastic::constitutive;
using namespace clastic::constitutive::testing;

class RandomStates : public ::testing::TestWithParam<Variant> {};

TEST_P(RandomStates, NoNanAndAValidStatus) {
  const Variant& var = GetParam();
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> u(0, 1), sym(-1, 1);
  const int n = 2000;
  for (Elasticity el :
       {Elasticity::ConstantPoisson, Elasticity::ConstantShear, Elasticity::Hyperelastic}) {
    if (!supports(var, el)) continue;
    const MccParameters par = with(var, sand(el));
    for (Integrator integ : {Integrator::Implicit, Integrator::Explicit}) {
      StepOptions o;
      o.integrator = integ;
      o.tolerance = integ == Integrator::Implicit ? 1e-10 : 1e-5;
      o.max_substeps = 20000; // bounded work per call in this test
      int n_ok = 0, n_cut = 0, n_failed = 0, n_plastic = 0;
      for (int k = 0; k < n; ++k) {
        const double pc = std::pow(10.0, 3 + 4 * u(rng));   // 1 kPa .. 10 MPa
        const double p = pc * (k % 10 == 0 ? 0.0 : u(rng)); // some at p = 0
        const double qmax = yield_ratio(par) * std::sqrt(std::max(p * (pc - p), 0.0));
        const double q = qmax * 1.2 * u(rng); // some outside the surface
        Vec6 dir;
        for (int i = 0; i < 6; ++i)
          dir[i] = sym(rng);
        Vec6 dev = dir;
        dev.head<3>().array() -= dir.head<3>().mean();
        const double qd = deviator_q(dev);
        Vec6 stress = p * (Vec6() << 1, 1, 1, 0, 0, 0).finished();
        if (qd > 0) stress += (q / qd) * dev;
        MaterialState s;
        bool admissible = true;
        try {
          s = mcc_state_from_stress(par, stress, pc, 1.3 + u(rng));
        } catch (const clastic::Error&) { // p = 0, outside, or not representable (Houlsby)
          admissible = false;
          s.stress = stress;
          pc_of(s) = pc;
          s.v = 1.5;
          if (el == Elasticity::Hyperelastic) s.eps_e.setZero(); // inconsistent on purpose
        }
        Vec6 d;
        for (int i = 0; i < 6; ++i)
          d[i] = sym(rng);
        d *= std::pow(10.0, -8 + 7 * u(rng));
        const StepResult r = step_of(var, par, o, s, d);
        switch (r.status) {
        case StepStatus::Ok: {
          ++n_ok;
          n_plastic += r.plastic;
          ASSERT_TRUE(r.state.stress.allFinite() && r.tangent.allFinite() &&
                      std::isfinite(pc_of(r.state)) && std::isfinite(r.state.v))
              << "k = " << k;
          const double pe = mean_stress(r.state.stress);
          EXPECT_GE(pe, par.p_floor * (1 - 1e-12)) << "k = " << k;
          EXPECT_LE(f_rel(par, r.state), 1e-6) << "k = " << k;
          if (var.breakage) {
            EXPECT_GE(breakage_of(r.state), breakage_of(s)) << "k = " << k;
            EXPECT_LE(breakage_of(r.state), 1.0) << "k = " << k;
          }
          break;
        }
        case StepStatus::Cut:
          ++n_cut;
          EXPECT_GT(r.cut_factor, 0.0);
          EXPECT_LT(r.cut_factor, 1.0);
          EXPECT_GT(std::strlen(r.reason), 0u);
          break;
        case StepStatus::Failed:
          ++n_failed;
          EXPECT_FALSE(admissible) << "k = " << k << ": " << r.reason;
          EXPECT_GT(std::strlen(r.reason), 0u);
          break;
        default:
          FAIL() << "invalid status";
        }
      }
      std::printf("  %-22s %-16s %-8s ok %d (plastic %d), cut %d, failed %d of %d\n", var.name,
                  name_of(el), integ == Integrator::Implicit ? "implicit" : "explicit", n_ok,
                  n_plastic, n_cut, n_failed, n);
      // A Cut is the exception, not a way to pass: measured 0 or 1 of 2000 for every model,
      // elasticity and integrator; plastic steps are 102 to 700 of them.
      EXPECT_LE(n_cut, n / 200);
      EXPECT_GE(n_plastic, n / 40);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Models, RandomStates, ::testing::ValuesIn(variants()), variant_name);
