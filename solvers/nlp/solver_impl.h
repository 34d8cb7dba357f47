// Shared by the NLP backends; not part of the public interface.
#pragma once

#include <chrono>
#include <string>

#include "solvers/common/errors.h"
#include "solvers/nlp/solver.h"

namespace concord::nlp::detail {

// The source named by option errors: InputError(kOptionsSource, option, what was expected).
inline constexpr const char* kOptionsSource = "nlp::SolverOptions";

// Throw InputError naming the option (or the solver) and what was expected.
void ValidateOptions(const SolverOptions& options);
void ValidateProblem(const Problem& problem, const std::string& solver);

// Recomputes objective and violation at result.x from the problem, and demotes kOptimal and
// kFeasible to kFailed when that point is not feasible to options.constraint_tolerance (or the
// objective is not finite). An evaluator throwing here is a failure too.
void Certify(const Problem& problem, SolveResult& result);

// Starting point for backends that need it inside the bounds.
Eigen::VectorXd ClampToBounds(const Problem& problem, const Eigen::VectorXd& x);

std::string FormatNumber(double value);

class Stopwatch {
 public:
  double Seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace concord::nlp::detail
