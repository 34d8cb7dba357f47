// SDPA 7 through its callable library (sdpa_call.h). Built in when CMake finds libsdpa
// (CONCORD_HAVE_SDPA); otherwise SdpaAvailable() is false and the backend says so.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <mutex>

#include "solvers/common/errors.h"
#include "solvers/sdp/sdp.h"

#ifdef CONCORD_HAVE_SDPA
#include <sdpa_call.h>
#endif

#ifdef CONCORD_HAVE_SDPA

namespace {

// SDPA calls exit(0) when LAPACK fails inside it (e.g. "getMinEigenValue:: cannot decomposition"
// on a matrix gone NaN): a library ending the process with success. Every executable linking
// concord::solvers is linked with --wrap=exit (solvers/CMakeLists.txt), so exit lands here: inside
// a solve it throws (unwinding through SDPA's C++ frames) and the solve reports the abort;
// anywhere else it is the real exit.
struct SdpaAborted {};
thread_local bool inside_sdpa = false;

}  // namespace

extern "C" [[noreturn]] void __real_exit(int status);
extern "C" [[noreturn]] void __wrap_exit(int status) {
  if (inside_sdpa) throw SdpaAborted{};
  __real_exit(status);
}

#endif

namespace concord::sdp {

#ifdef CONCORD_HAVE_SDPA

namespace {

void Input(SDPA& s, const Problem& p) {
  s.inputConstraintNumber(p.m());
  s.inputBlockNumber(static_cast<int>(p.blocks.size()));
  for (std::size_t b = 0; b < p.blocks.size(); ++b) {
    s.inputBlockSize(static_cast<int>(b) + 1, p.blocks[b]);
    s.inputBlockType(static_cast<int>(b) + 1, p.blocks[b] < 0 ? SDPA::LP : SDPA::SDP);
  }
  s.initializeUpperTriangleSpace();
  for (int k = 0; k < p.m(); ++k) s.inputCVec(k + 1, p.c(k));
  for (const Entry& e : p.entries) s.inputElement(e.k, e.block + 1, e.i + 1, e.j + 1, e.value);
  s.initializeUpperTriangle();
}

// SDPA's block l (1-based) of a result matrix: n x n (symmetric block) or a column (diagonal).
Eigen::MatrixXd Block(const double* data, int size) {
  if (size < 0) return Eigen::Map<const Eigen::VectorXd>(data, -size);
  return Eigen::Map<const Eigen::MatrixXd>(data, size, size);
}

// SDPA reports numerical trouble ("Step length is too small", "Strange behavior") on std::cout
// whatever its display setting; libraries never print, so cout goes nowhere during a solve. One
// solve at a time: the stream is process-wide (and SDPA's thread-safety is not documented).
class QuietCout {
 public:
  QuietCout() : lock_(Mutex()), saved_(std::cout.rdbuf(nullptr)) {}
  ~QuietCout() { std::cout.rdbuf(saved_); }
  QuietCout(const QuietCout&) = delete;
  QuietCout& operator=(const QuietCout&) = delete;

 private:
  static std::mutex& Mutex() {
    static std::mutex m;
    return m;
  }
  std::lock_guard<std::mutex> lock_;
  std::streambuf* saved_;
};

}  // namespace

bool SdpaAvailable() { return true; }

namespace {

double RelativeGap(double p, double d) {
  return std::abs(p - d) / std::max(1e-300, 0.5 * (std::abs(p) + std::abs(d)));
}

Result SolveOnce(const Problem& p, const Options& o, double lambda_star, SDPA::ParameterType type) {
  const QuietCout quiet;
  SDPA s;
  s.setParameterType(type);
  s.setParameterEpsilonStar(o.epsilon_star);
  s.setParameterEpsilonDash(o.epsilon_dash);
  s.setParameterMaxIteration(o.max_iterations);
  s.setParameterLambdaStar(lambda_star);
  s.setDisplay(nullptr);
  s.setResultFile(nullptr);
  s.setNumThreads(1);
  Result r;
  r.lambda_star = lambda_star;
  inside_sdpa = true;
  try {
    Input(s, p);
    s.initializeSolve();
    s.solve();
  } catch (const SdpaAborted&) {
    inside_sdpa = false;
    r.aborted = true;
    return r;
  }
  inside_sdpa = false;
  r.phase = static_cast<Phase>(s.getPhaseValue());
  r.x = Eigen::Map<const Eigen::VectorXd>(s.getResultXVec(), p.m());
  for (std::size_t b = 0; b < p.blocks.size(); ++b) {
    r.X.push_back(Block(s.getResultXMat(static_cast<int>(b) + 1), p.blocks[b]));
    r.Y.push_back(Block(s.getResultYMat(static_cast<int>(b) + 1), p.blocks[b]));
  }
  r.primal_objective = s.getPrimalObj();
  r.dual_objective = s.getDualObj();
  r.primal_error = s.getPrimalError();
  r.dual_error = s.getDualError();
  r.iterations = s.getIteration();
  s.terminate();
  return r;
}

bool Decided(Phase phase) {
  return phase == Phase::kOptimal || phase == Phase::kPrimalDualFeasible || LmiInfeasible(phase) || LmiUnbounded(phase);
}

bool Converged(Phase phase) { return phase == Phase::kOptimal || phase == Phase::kPrimalDualFeasible; }

// The first λ* whose run SDPA decides; a converged run above the target gap is tried again with
// SDPA's other two parameter sets (unstable-but-fast, stable-but-slow), and the smallest gap kept.
Result FirstDecided(const Problem& p, const Options& o) {
  Result r;
  for (double lambda_star : o.lambda_stars) {
    r = SolveOnce(p, o, lambda_star, SDPA::PARAMETER_DEFAULT);
    if (Decided(r.phase)) break;
  }
  int iterations = r.iterations;
  for (auto type : {SDPA::PARAMETER_UNSTABLE_BUT_FAST, SDPA::PARAMETER_STABLE_BUT_SLOW}) {
    if (!Converged(r.phase) || RelativeGap(r.primal_objective, r.dual_objective) <= o.target_gap) break;
    Result again = SolveOnce(p, o, r.lambda_star, type);
    iterations += again.iterations;
    if (Converged(again.phase) && again.primal_error <= o.epsilon_dash * 1e3 && again.dual_error <= o.epsilon_dash * 1e3 &&
        RelativeGap(again.primal_objective, again.dual_objective) < RelativeGap(r.primal_objective, r.dual_objective))
      r = std::move(again);
  }
  r.iterations = iterations;
  return r;
}

// The answer of the problem with its cost multiplied by k, in the original's units.
void Unscale(Result& r, double k) {
  r.primal_objective /= k;
  r.dual_objective /= k;
  for (Eigen::MatrixXd& Y : r.Y) Y /= k;
  r.cost_scale = k;
}

}  // namespace

Result SolveSdpa(const Problem& p, const Options& o) {
  CONCORD_THROW_UNLESS(p.m() > 0 && !p.blocks.empty() && !o.lambda_stars.empty(), "an SDP needs variables and blocks");
  bool finite = p.c.allFinite();
  for (const Entry& e : p.entries) finite = finite && std::isfinite(e.value);
  CONCORD_THROW_UNLESS(finite, "an SDP with a coefficient that is not finite");
  Result r = FirstDecided(p, o);
  // SDPA measures its gap against max(1, |objective|): an optimum far below 1 is solved to an
  // absolute, not a relative, accuracy. Solved again with the cost scaled to an optimum near 1.
  const double size = std::abs(r.primal_objective);
  if (Converged(r.phase) && size > 0 && size < o.rescale_below) {
    const double k = std::min(1.0 / size, o.max_cost_scale);
    Problem scaled = p;
    scaled.c *= k;
    Result again = FirstDecided(scaled, o);
    if (Converged(again.phase)) {
      again.iterations += r.iterations;
      Unscale(again, k);
      r = std::move(again);
    }
  }
  r.gap = RelativeGap(r.primal_objective, r.dual_objective);
  return r;
}

#else

bool SdpaAvailable() { return false; }

Result SolveSdpa(const Problem&, const Options&) {
  CONCORD_THROW_UNLESS(false, "concord was built without SDPA (libsdpa-dev)");
}

#endif

}  // namespace concord::sdp
