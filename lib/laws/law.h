// Control laws: u_i and the adaptive states' derivatives from robot i's local information.
// Adding a law is one file (lib/laws/<name>.cpp: its options struct, the law, a LawPlugin) plus
// one registration line in lib/laws/registry.cpp; docs/extending.md shows one.
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "lib/model/agent.h"
#include "lib/model/gains.h"
#include "lib/model/graph.h"
#include "lib/model/per_robot.h"
#include "lib/laws/options.h"

namespace concord {

// What robot i may use, as views into the network's buffers (valid during one evaluation).
struct RobotContext {
  int i = 0;            // 1..N
  int followers = 0;    // N
  const Agent* agent = nullptr;
  const AgentGains* gains = nullptr;
  const Graph* graph = nullptr;
  const Agent* leader = nullptr;
  const double* x = nullptr;       // x_i
  const double* xi_all = nullptr;  // xi_j = x_j - x_0 - d_j at (j - 1) * n, j = 1..N
  const double* eta = nullptr;     // eta_i = sum_j a_ij (xi_i - xi_j) + g_i xi_i
  const double* x0 = nullptr;      // leader state
  const double* u0 = nullptr;      // leader input
};

// Partial derivatives of robot i's law outputs, u_i (m entries) and zdot_i (na entries), each with
// respect to one input while the others are held: x_i, xi_i, eta_i, z_i and, for laws that use
// neighbours' errors one by one, the relative errors rel_ij = xi_i - xi_j of the in-neighbours
// (dzdot_drel[k]: the k-th of Graph::InNeighbours(i)). Any function of the xi_j can be written in
// xi_i and the rel_ij; rel_ij is what robot i measures and never involves the leader, so a law's
// pattern does not pick up the leader where only differences enter. The network applies the
// chain rule. Sized once by the network; laws fill it in place.
struct LawJacobian {
  Eigen::MatrixXd du_dx, du_dxi, du_deta;              // m x n
  Eigen::MatrixXd du_dz;                               // m x na
  Eigen::MatrixXd dzdot_dx, dzdot_dxi, dzdot_deta;     // na x n
  Eigen::MatrixXd dzdot_dz;                            // na x na
  std::vector<Eigen::MatrixXd> dzdot_drel;             // na x n per in-neighbour
  void Resize(int n, int m, int na, int neighbours);
  void SetZero();
};

// LawJacobian's blocks seen with sizes fixed at compile time where they are (Nn = n, Mm = m, Na = na;
// or Eigen::Dynamic), so that a law's partials run as fixed-size code on the network's storage.
template <int Nn, int Mm, int Na>
struct LawJacobianView {
  template <int R, int C>
  using M = Eigen::Map<Eigen::Matrix<double, R, C>>;
  explicit LawJacobianView(LawJacobian& J)
      : du_dx(J.du_dx.data(), J.du_dx.rows(), J.du_dx.cols()),
        du_dxi(J.du_dxi.data(), J.du_dxi.rows(), J.du_dxi.cols()),
        du_deta(J.du_deta.data(), J.du_deta.rows(), J.du_deta.cols()),
        du_dz(J.du_dz.data(), J.du_dz.rows(), J.du_dz.cols()),
        dzdot_dx(J.dzdot_dx.data(), J.dzdot_dx.rows(), J.dzdot_dx.cols()),
        dzdot_dxi(J.dzdot_dxi.data(), J.dzdot_dxi.rows(), J.dzdot_dxi.cols()),
        dzdot_deta(J.dzdot_deta.data(), J.dzdot_deta.rows(), J.dzdot_deta.cols()),
        dzdot_dz(J.dzdot_dz.data(), J.dzdot_dz.rows(), J.dzdot_dz.cols()),
        rel(J.dzdot_drel) {}
  M<Mm, Nn> du_dx, du_dxi, du_deta;
  M<Mm, Na> du_dz;
  M<Na, Nn> dzdot_dx, dzdot_dxi, dzdot_deta;
  M<Na, Na> dzdot_dz;
  M<Na, Nn> dzdot_drel(std::size_t k) { return M<Na, Nn>(rel[k].data(), rel[k].rows(), rel[k].cols()); }
  std::vector<Eigen::MatrixXd>& rel;
};

// 1 where M is nonzero, 0 elsewhere: for JacobianStructure.
Eigen::MatrixXd Structure(const Eigen::MatrixXd& M);

// What an adaptive state is to the analysis of Theorem 1: V of (9) has (c_i - gamma_i1)^2 for the
// gain on the consensus feedback and (beta_i - gamma_i2)^2 for the gain on B_i^T x_i. The analysis
// finds a law's states by role, never by name.
enum class AdaptiveRole {
  kCouplingGain,  // c_i of (4): multiplies K_i eta_i
  kFeedbackGain,  // beta_i of (4): multiplies B_i^T x_i
  kOther,         // not a term of (9)
};

struct AdaptiveState {
  std::string name;  // in outputs: trajectory columns, plots (e.g. "c", "beta")
  AdaptiveRole role = AdaptiveRole::kOther;
};

// The network a law's kernel serves, fixed for the kernel's life (the network owns the arrays and
// outlives its kernel): robot i's agent, gains and in-neighbours, the graph in compressed sparse
// row form, and the robots that compute a control.
struct NetworkStructure {
  int followers = 0, n = 0, m = 0, na = 0;
  const Agent* leader = nullptr;
  const double* u0 = nullptr;                // leader input (m)
  std::span<const Agent* const> agents;      // [i - 1]: robot i
  std::span<const AgentGains* const> gains;  // [i - 1]: robot i
  const Graph* graph = nullptr;
  // Robot i hears robots in_j[k] + 1 with weights in_w[k], k in [in_ptr[i - 1], in_ptr[i]), in
  // increasing j (Graph::InNeighbours' order); g[i - 1] = g_i.
  std::span<const int> in_ptr, in_j;
  std::span<const double> in_w, g;
  std::span<const int> active;  // robots (1..N, increasing) that compute u_i and zdot_i
  std::span<const char> stopped;  // [i - 1]: robot i's state is frozen (empty: none is)
  // A kernel may evaluate two robots at once (one per SIMD lane) when it gives each the bits of
  // the one-robot path; false asks for one at a time (tests compare the two).
  bool pair_robots = true;
};

// One sweep's buffers, robot-major and contiguous: robot i's entries at (i - 1) * n (xi, xdot),
// (i - 1) * m (u) and (i - 1) * na (zdot).
struct NetworkPass {
  const double* y = nullptr;  // the closed loop's state [x_0, x_1, ..., x_N, z_1, ..., z_N]
  double* xi = nullptr;       // out: xi_i = x_i - x_0 - d_i
  double* u = nullptr;        // out: u_i (0 for a robot that computes no control)
  double* xdot = nullptr;     // out: x_i' = A_i x_i + B_i u_i without faults (0: stopped)
  double* zdot = nullptr;     // out: z_i' (0 for a robot that computes no control)
  double* copy = nullptr;     // out, unless null: y itself, entry by entry (the caller's cache)
  // out, unless null: robot i's metric integrands at (i - 1) * kPassMetrics: e_v^2, |e_v|, e_p^2,
  // |e_p|, |u_i|^2 with e_v = x_i[vx_i] - x_0[vx_i] and e_p = xi_i[px_i] (the agents' indices).
  double* metrics = nullptr;
};
inline constexpr int kPassMetrics = 5;

// A law's evaluation over the whole network at once, prepared for one network: the fast path of
// the right-hand side (lib/laws/kernel.h builds one from a law's formula).
class LawKernel {
 public:
  virtual ~LawKernel() = default;
  // Every follower's xi, u, x' (faults left to the caller) and z' at p.y, with u and z' as
  // ControlLaw::Evaluate gives them and the drift as the network computes it, to the bit. True
  // when every x' and z' written is finite. Must not allocate.
  // With p.metrics, the metric integrands too, and true only when they are finite as well.
  virtual bool Sweep(const NetworkPass& p) = 0;
  // Robots the sweep evaluates two at a time (NetworkStructure::pair_robots); for tests.
  virtual int PairedRobots() const { return 0; }
};

// Eigen's dynamic-size matrix-vector products start their sums from +0, its fixed-size ones from
// the first term, so an exactly zero result can come out as -0 from a fixed-size kernel where the
// per-robot path gives +0. Adding +0 turns -0 into +0 and leaves every other value unchanged:
// kernels apply it to their outputs so that both paths agree to the bit (printed u included).
inline void PositiveZeros(double* v, int n) {
  for (int k = 0; k < n; ++k) v[k] += 0.0;
}

class ControlLaw {
 public:
  virtual ~ControlLaw() = default;
  virtual std::string name() const = 0;
  // Each robot's adaptive states, in the order of z_i.
  virtual std::vector<AdaptiveState> AdaptiveStates() const = 0;
  std::vector<std::string> AdaptiveNames() const;
  // Index in z_i of the state with that role, or -1.
  int AdaptiveIndex(AdaptiveRole role) const;
  // Called once before a run; precompute per-robot data here, never in Evaluate.
  virtual void Prepare(const std::vector<Agent>& followers, const Agent& leader) {}
  virtual void InitialAdaptive(int i, double* z) const = 0;
  // u (m entries) and zdot (AdaptiveNames().size() entries). Must not allocate.
  virtual void Evaluate(const RobotContext& ctx, const double* z, double* u, double* zdot) = 0;
  // Optional fast path: a kernel for one network, made once when the network is built. nullptr
  // (the default): the network calls Evaluate robot by robot.
  virtual std::unique_ptr<LawKernel> MakeKernel(const NetworkStructure& net) const { return nullptr; }
  // Analytic partial derivatives (for implicit integrators with sparse linear solvers). Optional:
  // a law without them leaves the network without an analytic Jacobian.
  virtual bool HasJacobian() const { return false; }
  // Marks (nonzero) every entry of mask that can be nonzero at some state for robot ctx.i. mask
  // arrives sized and zeroed; ctx holds i, followers, agent, gains and graph, but no state: the
  // structure follows from the law's form, readings, parameters and gains only.
  virtual void JacobianStructure(const RobotContext& ctx, LawJacobian& mask) const {}
  // The partials at (ctx, z). J arrives sized and zeroed; write only the nonzero blocks. Must not
  // allocate.
  virtual void Jacobian(const RobotContext& ctx, const double* z, LawJacobian& J) {}
  // (key, value) of every reading and parameter this law applies, for the outputs.
  virtual std::vector<std::pair<std::string, std::string>> Readings() const = 0;
};

}  // namespace concord
