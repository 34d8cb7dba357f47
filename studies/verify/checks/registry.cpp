// The built-in checks, one line each, in report order: the rows of verify's report.json and
// report.html follow this list (conditions.h says how robots and loops interleave).
#include "studies/verify/checks/assumptions.h"
#include "studies/verify/checks/check.h"
#include "studies/verify/checks/eq08_lmi.h"
#include "studies/verify/checks/eq09_lyapunov.h"
#include "studies/verify/checks/eq14_step_norm.h"
#include "studies/verify/checks/eq20_bound.h"
#include "studies/verify/checks/gains.h"
#include "studies/verify/checks/r_lg.h"
#include "studies/verify/checks/remark2.h"

namespace concord {

void RegisterBuiltinChecks(Registry<CheckEntry>& checks) {
  // static, per robot
  checks.Add(PSymmetricCheck());
  checks.Add(PPositiveDefiniteCheck());
  checks.Add(LmiForm8Check());
  checks.Add(LmiProofFormCheck());
  checks.Add(QminGt2Check());
  checks.Add(KConsistentCheck());
  checks.Add(GammaConsistentCheck());
  checks.Add(ControllableCheck());
  checks.Add(ConvergenceRateCheck());
  // static, the network
  checks.Add(SpanningTreeCheck());
  checks.Add(Lemma1Check());
  checks.Add(RLgGeICheck());
  // dynamic
  checks.Add(VdotNonpositiveCheck());
  checks.Add(DynamicMarginCheck());
  checks.Add(Step14NormCheck());
  checks.Add(CGtGamma1Check());
  checks.Add(GainsBoundedCheck());
  checks.Add(UltimateBoundXiCheck());
}

Registry<CheckEntry>& VerifyChecks() {
  static Registry<CheckEntry>* checks = [] {
    auto* r = new Registry<CheckEntry>("verify check");
    RegisterBuiltinChecks(*r);
    return r;
  }();
  return *checks;
}

}  // namespace concord
