// A semidefinite program in SDPA's standard form, its solution by SDPA 7 (the callable C++
// library of Debian's libsdpa-dev), and its text in SDPA's sparse format (.dat-s).
//
//   primal: minimise cᵀx subject to  X = Σ_k x_k F_k − F_0 ⪰ 0   (block diagonal)
//   dual:   maximise ⟨F_0, Y⟩ subject to ⟨F_k, Y⟩ = c_k, Y ⪰ 0
//
// A block is a symmetric matrix block (size > 0) or a diagonal, linear-programming block (size
// < 0, |size| entries). Generic numerics: no robots.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace concord::sdp {

// One entry of F_k (k = 0: the constant F_0) in block `block`, row i <= column j (0-based).
struct Entry {
  int k = 0, block = 0, i = 0, j = 0;
  double value = 0.0;
};

struct Problem {
  std::vector<int> blocks;  // sizes; negative: a diagonal block
  Eigen::VectorXd c;        // the cost; its size is the number of variables m
  std::vector<Entry> entries;
  int m() const { return static_cast<int>(c.size()); }
  // Adds the upper triangle's nonzeros of the symmetric F (|F| > 0) as F_k's part in `block`.
  void Add(int k, int block, const Eigen::MatrixXd& F);
};

// SDPA's verdict (its phase value), as SDPA names it.
enum class Phase { kNoInfo, kPrimalFeasible, kDualFeasible, kPrimalDualFeasible, kPrimalDualInfeasible,
                   kPrimalFeasibleDualInfeasible, kPrimalInfeasibleDualFeasible, kOptimal,
                   kPrimalUnbounded, kDualUnbounded };
std::string ToString(Phase phase);  // SDPA's strings: noINFO, pFEAS, ..., pdOPT, pUNBD, dUNBD

struct Options {
  double epsilon_star = 1e-8;  // SDPA's relative gap tolerance
  double epsilon_dash = 1e-8;  // SDPA's feasibility tolerance
  int max_iterations = 100;
  // SDPA's initial point is λ* I (primal and dual); it must exceed the solution's scale. Tried
  // in turn until SDPA ends in a phase other than noINFO, pdINF or the one-sided pFEAS / dFEAS.
  std::vector<double> lambda_stars = {1e2, 1e4, 1e6};
  // An optimum below this in size is solved again with the cost scaled by 1 / |optimum| (at most
  // max_cost_scale): SDPA's gap is relative to max(1, |objective|).
  double rescale_below = 0.5;
  // A converged run with a larger relative gap is tried again with SDPA's other parameter sets.
  double target_gap = 5e-7;
  double max_cost_scale = 1e4;
};

struct Result {
  Phase phase = Phase::kNoInfo;
  Eigen::VectorXd x;                   // the primal variables
  std::vector<Eigen::MatrixXd> X, Y;   // the primal slack and the dual, per block (diagonal: a column)
  double primal_objective = 0.0, dual_objective = 0.0;
  double gap = 0.0;                    // |cᵀx − ⟨F_0, Y⟩| / ((|cᵀx| + |⟨F_0, Y⟩|) / 2), relative
  double cost_scale = 1.0;             // the factor the cost was solved with (see Options)
  double primal_error = 0.0, dual_error = 0.0;  // SDPA's feasibility errors
  int iterations = 0;         // of every attempt
  double lambda_star = 0.0;   // the attempt's λ*
  bool aborted = false;       // SDPA gave up inside (it calls exit; see sdpa.cpp): phase noINFO
};

// False when concord was built without SDPA.
bool SdpaAvailable();
// SDPA's verdict names its own primal, the problem over Y (min ⟨−F_0, Y⟩ ...), so for the LMI
// over x: pUNBD or pFEAS_dINF mean no x exists (infeasible), dUNBD or pINF_dFEAS that cᵀx is
// unbounded below.
bool LmiInfeasible(Phase phase);
bool LmiUnbounded(Phase phase);

// Solves with SDPA 7 on one thread (its own and OpenBLAS's are set by the caller's process).
// Throws InternalError when SDPA is not built in.
Result SolveSdpa(const Problem& problem, const Options& options = {});

// SDPA's sparse input format: a comment line, m, the number of blocks, their sizes, c, then one
// line "k block i j value" per entry (1-based blocks and indices), readable by SDPA's own `sdpa`,
// CVXOPT's and most SDP solvers' readers. Numbers with 17 significant digits.
void WriteSdpaSparse(const Problem& problem, std::ostream& out, const std::string& comment);

}  // namespace concord::sdp
