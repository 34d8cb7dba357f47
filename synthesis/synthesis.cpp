#include "synthesis/synthesis.h"

#include <chrono>
#include <mutex>

#include <fmt/format.h>

#include "lib/model/gains.h"
#include "solvers/common/errors.h"
#include "solvers/linalg/certificates.h"
#include "synthesis/objectives/objective.h"

namespace concord::synthesis {

namespace {

// The backend that takes the request; throws for one it cannot take.
const SynthBackend& Check(int robot, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const SynthOptions& o) {
  const int n = static_cast<int>(A.rows());
  const std::string who = fmt::format("robot {}", robot);
  if (A.cols() != n) throw DimensionError(who, "", "A", A.rows(), A.cols(), n, n);
  if (B.rows() != n) throw DimensionError(who, "", "B", B.rows(), B.cols(), n, -1);
  if (!(o.epsilon > 0)) throw InputError(who, "epsilon", "must be > 0");
  if (!(o.qmin > 0) && o.objective != Objective::kMaxQmin) throw InputError(who, "qmin", "must be > 0");
  if (o.Q && (o.Q->rows() != n || o.Q->cols() != n)) throw DimensionError(who, "", "Q", o.Q->rows(), o.Q->cols(), n, n);
  if (o.Q && !(linalg::MinEigSym(*o.Q) > 0)) throw InputError(who, "Q", "must be positive definite");
  const SynthBackend& b = SynthBackends().Get(o.backend, who, "backend");
  if (!b.refusal.empty()) throw InputError(who, "backend", b.name + ": " + b.refusal);
  if (!Supports(b.name, o.form, o.objective))
    throw InputError(who, "backend",
                     fmt::format("{} cannot solve objective {} of form {}{}", b.name, o.objective, o.form, b.scope));
  CONCORD_THROW_UNLESS(static_cast<bool>(b.solve), "synthesis backend '" + b.name + "' has no solve");
  return b;
}

AgentResult FromAnalytic(const AnalyticAnswer& a) {
  AgentResult r;
  r.status = a.status;
  r.objective = a.objective;
  r.supremum = a.supremum;
  r.evidence = a.evidence;
  return r;
}

// Ipopt 3.11 with MUMPS keeps global state: one solve at a time, whichever thread asks.
// Recursive: an Ipopt solve may first run another one for the same robot (a max-rate or
// max-qmin request finds its supremum first, backends/nlp.cpp).
std::recursive_mutex& IpoptMutex() {
  static std::recursive_mutex m;
  return m;
}

}  // namespace

AgentResult SynthesizeAgent(int robot, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const SynthOptions& o) {
  const SynthBackend& backend = Check(robot, A, B, o);
  std::unique_lock<std::recursive_mutex> serial(IpoptMutex(), std::defer_lock);
  if (backend.family == "ipopt") serial.lock();
  const auto t0 = std::chrono::steady_clock::now();
  const int n = static_cast<int>(A.rows());
  const Eigen::MatrixXd Q = o.Q ? *o.Q : Eigen::MatrixXd(o.qmin * Eigen::MatrixXd::Identity(n, n));
  const AgentRequest request{robot, A, B, o, Q, FormOf(o.form), ObjectiveOf(o.objective)};
  const std::optional<AnalyticAnswer> analytic = request.form.Analytic(A, B, o);
  AgentResult r = analytic ? FromAnalytic(*analytic) : backend.solve(request);
  r.robot = robot;
  r.backend = backend.name;
  r.options = o;
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (r.P.size()) {
    r.K = GainK(r.P, B, o.gain_convention);
    r.Gamma = GainGamma(r.P, B, o.gain_convention);
  }
  return r;
}

}  // namespace concord::synthesis
