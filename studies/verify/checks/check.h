// The checks of Theorem 1's conditions: typed ids, the row each check writes per robot (or per
// reading), what a check reads, and the registry that lists them (registry.cpp, in report order).
// Each check is defined in the file named after what it checks: eq08_lmi, eq09_lyapunov,
// eq14_step_norm, eq20_bound, r_lg (r(L + G) >= I, Lemma 1), gains (P_i, K_i, Gamma_i of the
// theorem's statement), assumptions (1 and 2), remark2.
#pragma once

#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "lib/network/simulation.h"
#include "lib/network/state_layout.h"
#include "lib/scenario/scenario.h"
#include "lib/theorem1/eq09_lyapunov.h"
#include "lib/theorem1/eq20_bound.h"
#include "lib/theorem1/series_summary.h"
#include "solvers/common/registry.h"
#include "solvers/verified/definiteness.h"

namespace concord {

// In report order (static, then dynamic). ToString gives the id written into report.json.
enum class CheckId {
  kPSymmetric,
  kPPositiveDefinite,
  kLmiForm8,
  kLmiProofForm,
  kQminGt2,
  kKConsistent,
  kGammaConsistent,
  kControllable,
  kConvergenceRate,
  kSpanningTree,
  kLemma1LgSymmetricPd,
  kRLgGeI,
  kVdotNonpositive,
  kDynamicMargin,
  kStep14Norm,
  kCGtGamma1,
  kGainsBounded,
  kUltimateBoundXi,
};
constexpr int kCheckIdCount = static_cast<int>(CheckId::kUltimateBoundXi) + 1;
const char* ToString(CheckId id);

enum class CheckScope { kRobot, kNetwork };
enum class CheckPhase {
  kStatic,   // from the scenario and its gains alone
  kDynamic,  // along a simulation of the scenario
};
const char* ToString(CheckScope scope);  // robot | network
const char* ToString(CheckPhase phase);  // static | dynamic

// What a robot-scope check is evaluated over besides the robot, which also fixes where its rows
// go in the report (conditions.h).
enum class CheckLoop {
  kOnce,               // once per robot (robot scope) or once (network scope)
  kEachLmiForm,        // static, robot scope: per robot, per form of (8) (eq08_lmi.h, LmiForm)
  kEachAdaptiveState,  // dynamic, robot scope: per adaptive state of the law, per robot
};

// One row of the report: a check of one robot (or of the network) under one reading.
struct ConditionCheck {
  CheckId id = CheckId::kPSymmetric;
  int robot = 0;        // 1..N; 0: the network
  bool holds = false;
  double margin = 0.0;  // > 0 where it holds
  std::string detail;
  std::string reading;  // which interpretation of the paper, where there is more than one
  // False: the evidence does not cover what the check speaks of (a run that failed before its
  // horizon, a window after the horizon); holds is then false and detail says why, "not decided: ...".
  bool decided = true;
  // A definiteness claim's proof (solvers/verified): set on the rows that claim one (P_i > 0, the
  // condition matrix below -Q, r (L + G) - I >= 0 under the symmetric-part reading, Lemma 1), in
  // report.json as "proven" and "proof". holds stays the floating-point answer of today.
  std::optional<verified::Proof> proof;
  bool fails() const { return decided && !holds; }
  std::string scope() const;  // "robot 3" or "network"
  std::string Label() const;  // "id (scope, reading)": how summaries list a failing check
};
ConditionCheck RobotCheck(CheckId id, int i, bool holds, double margin, std::string detail, std::string reading = "");
ConditionCheck NetworkCheck(CheckId id, bool holds, double margin, std::string detail, std::string reading = "");
// A row that is neither yes nor no; detail becomes "not decided: why".
ConditionCheck NotDecidedCheck(CheckId id, int robot, const std::string& why, std::string reading = "");

// The range of adaptive state a of robot i over the run, and over its last 10 %.
struct AdaptiveRange {
  double lo = INFINITY, hi = -INFINITY, late_lo = INFINITY, late_hi = -INFINITY;
};

// A streamed run (its trajectory not kept, studies/verify/dynamic_recorder.h): the ranges and the
// last output time, accumulated sample by sample. ranges[a * N + i - 1]: adaptive state a, robot i.
struct StreamedRanges {
  std::vector<AdaptiveRange> ranges;
  double t_last = NAN;
};

// A run of the scenario and the series of (9) and (20) along it: what dynamic checks read.
struct RunInputs {
  RunInputs(const Scenario& s, const SimulationResult& r, const LyapunovSeries& L, const BoundSeries& B,
            const StreamedRanges* streamed = nullptr);
  const SimulationResult& run;
  const LyapunovSeries& lyapunov;
  const BoundSeries& bound;
  SeriesSummary summary;
  StateLayout layout;
  std::vector<std::string> adaptive_names;  // the law's, in the order of z_i
  int coupling = -1;                        // index of c_i in z_i (AdaptiveRole), -1: none
  const StreamedRanges* streamed = nullptr; // set: read instead of run.trajectory
  double t_last = NAN;                      // the run's last output time
};

AdaptiveRange RangeOf(const RunInputs& in, int i, int a);  // from the trajectory or streamed

struct CheckContext {
  const Scenario& scenario;
  const RunInputs* run = nullptr;  // dynamic checks only
  int robot = 0;                   // robot scope: 1..N
  int variant = 0;                 // kEachLmiForm: the LmiForm; kEachAdaptiveState: the index in z_i
};

using CheckFunction = std::function<void(const CheckContext&, std::vector<ConditionCheck>&)>;

struct CheckEntry {
  std::string name;     // ToString(id)
  std::string summary;  // one line (concord --list)
  CheckId id = CheckId::kPSymmetric;
  CheckScope scope = CheckScope::kRobot;
  CheckPhase phase = CheckPhase::kStatic;
  CheckLoop loop = CheckLoop::kOnce;
  CheckFunction run;  // appends its rows (none where it does not apply, e.g. c_gt_gamma1 for beta)
};

// name = ToString(id).
CheckEntry MakeCheck(CheckId id, CheckScope scope, CheckPhase phase, CheckLoop loop, std::string summary,
                     CheckFunction run);

// Every verify check, built in on first use (RegisterBuiltinChecks), in report order.
Registry<CheckEntry>& VerifyChecks();
void RegisterBuiltinChecks(Registry<CheckEntry>& checks);

}  // namespace concord
