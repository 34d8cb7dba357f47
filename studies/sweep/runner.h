// Runs a sweep's points over MPI ranks and threads. Points not done yet are dealt round-robin over
// the ranks; each rank's threads take its share in order; every result reaches rank 0, which
// hands it to one sink (journal, progress) one call at a time.
#pragma once

#include <functional>
#include <set>
#include <string>
#include <vector>

#include "studies/sweep/cluster.h"
#include "studies/sweep/journal.h"
#include "studies/sweep/point.h"

namespace concord {

struct SweepShare {
  std::size_t todo = 0;                  // points still to run, over every rank
  std::vector<const SweepPoint*> mine;   // this rank's
  std::size_t remote = 0;                // the other ranks'
};
SweepShare ShareOfRank(const std::vector<SweepPoint>& points, const std::set<int>& done, const Cluster& cluster);

// On rank 0: one finished point (its own, rank 0, or another rank's) and its journal line.
using SweepResultSink = std::function<void(const JournalEntry& entry, const std::string& line)>;

// Runs this rank's share in `jobs` threads (at most one per point); rank 0 receives the other
// ranks' results meanwhile. Every rank returns after the closing barrier.
void RunShare(const Cluster& cluster, SweepContext& ctx, const SweepShare& share, int jobs, std::size_t ncols,
              std::size_t npoints, const SweepResultSink& sink);

}  // namespace concord
