// Many robots' requests at once: identical agents solved once and shared, the distinct ones on
// K threads, with answers that do not depend on K (docs/synthesis.md, "Many robots").
#pragma once

#include <string>
#include <vector>

#include "synthesis/synthesis.h"

namespace concord::synthesis {

struct AgentProblem {
  int robot = 0;
  const Eigen::MatrixXd* A = nullptr;
  const Eigen::MatrixXd* B = nullptr;
};

// The bytes of (A, B) with their sizes: equal keys, bit-for-bit equal problems.
std::string ProblemKey(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B);

struct BatchStatistics {
  int robots = 0;
  int distinct = 0;  // solves run: robots whose (A, B) equal an earlier robot's share its answer
  int jobs = 1;
};

// For each problem, in order, one AgentResult per backend in `backends` (options with backend
// set to each in turn), as SynthesizeAgent gives it, with the problem's robot id. Robots with
// bit-for-bit equal A and B share one solve (the request is the same for all). jobs >= 1 threads
// run the distinct solves; Ipopt's are serialised (Ipopt 3.11 with MUMPS is not thread-safe, see
// SynthesizeAgent), the other backends run in parallel. The first exception, in problem order,
// is rethrown after every thread has stopped.
std::vector<std::vector<AgentResult>> SynthesizeAgents(const std::vector<AgentProblem>& problems,
                                                       const SynthOptions& options,
                                                       const std::vector<std::string>& backends, int jobs,
                                                       BatchStatistics* statistics = nullptr);

}  // namespace concord::synthesis
