// Links the installed clastic::constitutive: one MCC step from an isotropic state must give a
// finite stress and report Ok.
#include <clastic/constitutive/mcc.hpp>

#include <cmath>
#include <cstdio>

int main() {
  using namespace clastic::constitutive;
  MccParameters par;
  const MaterialState s0 = mcc_isotropic_state(par, 1e6, 1.0, 0.6);
  Vec6 de = Vec6::Zero();
  de[0] = 1e-4;
  const StepResult r = mcc_step(par, StepOptions{}, s0, de);
  const bool ok = r.status == StepStatus::Ok && std::isfinite(r.state.stress[0]) &&
                  r.state.stress[0] > s0.stress[0];
  std::printf("consumer: status %d sigma_xx %.6g\n", static_cast<int>(r.status), r.state.stress[0]);
  return ok ? 0 : 1;
}
