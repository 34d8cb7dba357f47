#include "synthesis/batch.h"

#include <algorithm>
#include <atomic>
#include <cstring>
#include <exception>
#include <system_error>
#include <map>
#include <string>
#include <thread>

#include "solvers/common/errors.h"
#include "solvers/common/interrupt.h"

namespace concord::synthesis {

std::string ProblemKey(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  const Eigen::Index dims[4] = {A.rows(), A.cols(), B.rows(), B.cols()};
  std::string k(reinterpret_cast<const char*>(dims), sizeof dims);
  k.append(reinterpret_cast<const char*>(A.data()), sizeof(double) * A.size());
  k.append(reinterpret_cast<const char*>(B.data()), sizeof(double) * B.size());
  return k;
}

std::vector<std::vector<AgentResult>> SynthesizeAgents(const std::vector<AgentProblem>& problems,
                                                       const SynthOptions& options,
                                                       const std::vector<std::string>& backends, int jobs,
                                                       BatchStatistics* statistics) {
  CONCORD_THROW_UNLESS(jobs >= 1, "SynthesizeAgents: jobs >= 1");
  // first[k]: the problem whose solve problem k shares (itself for a distinct one).
  std::vector<std::size_t> first(problems.size()), distinct;
  std::map<std::string, std::size_t> seen;
  for (std::size_t k = 0; k < problems.size(); ++k) {
    const auto [it, added] = seen.emplace(ProblemKey(*problems[k].A, *problems[k].B), k);
    first[k] = it->second;
    if (added) distinct.push_back(k);
  }
  SynthBackends();  // registered before any thread reads the registry
  std::vector<std::vector<AgentResult>> out(problems.size());
  std::vector<std::exception_ptr> errors(problems.size());
  std::atomic<std::size_t> next{0};
  auto work = [&]() {
    for (std::size_t d; (d = next.fetch_add(1)) < distinct.size();) {
      const std::size_t k = distinct[d];
      try {
        ThrowIfInterrupted();  // a signal stops the batch between robots (an Ipopt solve runs to its end)
        SynthOptions so = options;
        for (const auto& b : backends) {
          so.backend = b;
          out[k].push_back(SynthesizeAgent(problems[k].robot, *problems[k].A, *problems[k].B, so));
        }
      } catch (...) {
        errors[k] = std::current_exception();
      }
    }
  };
  const int threads = static_cast<int>(std::min<std::size_t>(jobs, std::max<std::size_t>(distinct.size(), 1)));
  std::vector<std::thread> pool;
  try {
    for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  } catch (const std::system_error&) {
    // Fewer threads than asked (a thread limit): the ones started and this one share the work.
  }
  work();
  for (auto& t : pool) t.join();
  for (std::size_t k = 0; k < problems.size(); ++k) {
    if (errors[first[k]]) std::rethrow_exception(errors[first[k]]);
    if (first[k] == k) continue;
    out[k] = out[first[k]];
    for (auto& r : out[k]) r.robot = problems[k].robot;
  }
  if (statistics)
    *statistics = {static_cast<int>(problems.size()), static_cast<int>(distinct.size()), static_cast<int>(pool.size()) + 1};
  return out;
}

}  // namespace concord::synthesis
