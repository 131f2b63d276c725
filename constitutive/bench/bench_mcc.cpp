// ns per mcc_step call: elastic and plastic steps, both integrators, each elasticity.
//
// The plastic case is the typical FE-step one: a state on the yield surface with a full 3-D
// deviator, loaded by a strain increment of 1e-4 (a few per cent of the elastic range). The
// explicit integrator's cost depends on its tolerance (StepOptions default 1e-8 here); the
// accuracy-versus-time table along whole paths is `clastic bench constitutive`.
#include "clastic/constitutive/mcc.hpp"

#include <benchmark/benchmark.h>

using namespace clastic::constitutive;

namespace {

MccParameters sand(Elasticity e) {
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
  return p;
}

/// A normally consolidated state sheared in 3-D until it sits on the yield surface.
MaterialState yielded(const MccParameters& par) {
  MaterialState s = mcc_isotropic_state(par, 1e6, 1.0, 0.8);
  Vec6 d;
  d << 1.0e-4, -0.3e-4, 0.2e-4, 0.5e-4, -0.4e-4, 0.3e-4;
  for (int i = 0; i < 30; ++i)
    s = mcc_step(par, StepOptions{}, s, d).state;
  return s;
}

void run(benchmark::State& st, Elasticity el, Integrator integ, bool plastic) {
  const MccParameters par = sand(el);
  StepOptions opt;
  opt.integrator = integ;
  const MaterialState s = yielded(par);
  Vec6 d;
  if (plastic)
    d << 1.0e-4, -0.2e-4, 0.4e-4, 0.5e-4, -0.3e-4, 0.2e-4;
  else
    d << -1.0e-4, -0.6e-4, -0.8e-4, -0.3e-4, 0.2e-4, -0.1e-4;
  const StepResult check = mcc_step(par, opt, s, d);
  if (check.status != StepStatus::Ok || check.plastic != plastic) {
    st.SkipWithError("benchmark case did not give the intended step");
    return;
  }
  for (auto _ : st) {
    StepResult r = mcc_step(par, opt, s, d);
    benchmark::DoNotOptimize(r);
  }
  st.counters["iterations"] = check.iterations;
  st.counters["substeps"] = check.substeps;
}

#define CLASTIC_MCC_BENCH(name, el, integ, plastic)                                                \
  void name(benchmark::State& st) {                                                                \
    run(st, el, integ, plastic);                                                                   \
  }                                                                                                \
  BENCHMARK(name)

CLASTIC_MCC_BENCH(Implicit_ConstantPoisson_Elastic, Elasticity::ConstantPoisson,
                  Integrator::Implicit, false);
CLASTIC_MCC_BENCH(Implicit_ConstantPoisson_Plastic, Elasticity::ConstantPoisson,
                  Integrator::Implicit, true);
CLASTIC_MCC_BENCH(Implicit_ConstantShear_Elastic, Elasticity::ConstantShear, Integrator::Implicit,
                  false);
CLASTIC_MCC_BENCH(Implicit_ConstantShear_Plastic, Elasticity::ConstantShear, Integrator::Implicit,
                  true);
CLASTIC_MCC_BENCH(Implicit_Hyperelastic_Elastic, Elasticity::Hyperelastic, Integrator::Implicit,
                  false);
CLASTIC_MCC_BENCH(Implicit_Hyperelastic_Plastic, Elasticity::Hyperelastic, Integrator::Implicit,
                  true);
CLASTIC_MCC_BENCH(Explicit_ConstantPoisson_Elastic, Elasticity::ConstantPoisson,
                  Integrator::Explicit, false);
CLASTIC_MCC_BENCH(Explicit_ConstantPoisson_Plastic, Elasticity::ConstantPoisson,
                  Integrator::Explicit, true);
CLASTIC_MCC_BENCH(Explicit_ConstantShear_Elastic, Elasticity::ConstantShear, Integrator::Explicit,
                  false);
CLASTIC_MCC_BENCH(Explicit_ConstantShear_Plastic, Elasticity::ConstantShear, Integrator::Explicit,
                  true);
CLASTIC_MCC_BENCH(Explicit_Hyperelastic_Elastic, Elasticity::Hyperelastic, Integrator::Explicit,
                  false);
CLASTIC_MCC_BENCH(Explicit_Hyperelastic_Plastic, Elasticity::Hyperelastic, Integrator::Explicit,
                  true);

} // namespace

BENCHMARK_MAIN();
