#include "studies/sweep/runner.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

#include "solvers/common/interrupt.h"

namespace concord {

SweepShare ShareOfRank(const std::vector<SweepPoint>& points, const std::set<int>& done, const Cluster& cluster) {
  SweepShare share;
  for (const auto& p : points) {
    if (done.count(p.index)) continue;
    if (static_cast<int>(share.todo % cluster.size()) == cluster.rank()) share.mine.push_back(&p);
    else share.remote += 1;
    share.todo += 1;
  }
  return share;
}

namespace {

// Rank 0's main thread: the other ranks' results, as they come.
void ReceiveRemote(const Cluster& cluster, std::size_t remote, std::size_t ncols, std::size_t npoints,
                   std::mutex& mutex, const SweepResultSink& sink) {
  for (std::size_t k = 0; k < remote; ++k) {
    ThrowIfInterrupted();
    int from = 0;
    const std::string line = cluster.Receive(&from);
    auto e = ParseJournalLine(line, ncols, npoints);
    if (!e) throw std::runtime_error(fmt::format("rank {} sent a result concord cannot read", from));
    std::lock_guard<std::mutex> lock(mutex);
    sink(*e, line);
  }
}

}  // namespace

void RunShare(const Cluster& cluster, SweepContext& ctx, const SweepShare& share, int jobs, std::size_t ncols,
              std::size_t npoints, const SweepResultSink& sink) {
  const bool root = cluster.rank() == 0;
  std::mutex mutex;  // the sink, MPI sends, the outbox
  const bool threads_may_send = cluster.threads_may_send();
  std::vector<std::string> outbox;  // ranks > 0 without thread support: sent after the run
  auto on_result = [&](const SweepPointResult& r) {
    std::lock_guard<std::mutex> lock(mutex);
    const std::string line = JournalLine(r, cluster.rank());
    if (root) sink({r, 0}, line);
    else if (threads_may_send) cluster.Send(line, 0);
    else outbox.push_back(line);
  };
  std::atomic<std::size_t> next{0};
  std::exception_ptr stopped;  // the first worker's exception (an interruption, a journal write)
  auto worker = [&] {
    try {
      for (std::size_t k; (k = next.fetch_add(1)) < share.mine.size();) {
        ThrowIfInterrupted();
        SweepPointResult r = RunSweepPoint(ctx, *share.mine[k]);
        ThrowIfInterrupted();  // a point that ended with the signal is run again on --resume
        on_result(r);
      }
    } catch (...) {
      next = share.mine.size();  // the other threads take no further point
      std::lock_guard<std::mutex> lock(mutex);
      if (!stopped) stopped = std::current_exception();
    }
  };
  const int threads = std::max(1, std::min<int>(jobs, static_cast<int>(share.mine.size())));
  std::vector<std::thread> pool;
  // Rank 0 receives on its main thread while its threads run its share.
  if (threads == 1 && !(root && cluster.distributed())) worker();
  else
    for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  if (root && cluster.distributed()) {
    try {
      ReceiveRemote(cluster, share.remote, ncols, npoints, mutex, sink);
    } catch (...) {  // the threads are joined before it goes on
      next = share.mine.size();
      std::lock_guard<std::mutex> lock(mutex);
      if (!stopped) stopped = std::current_exception();
    }
  }
  for (auto& t : pool) t.join();
  if (stopped) std::rethrow_exception(stopped);
  for (const auto& line : outbox) cluster.Send(line, 0);
  cluster.Barrier();
}

}  // namespace concord
