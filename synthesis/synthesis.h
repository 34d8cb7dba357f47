// Gain synthesis per agent: a P_i > 0 satisfying a matrix inequality of DESIGN.md ("Synthesis"),
// found by an NLP backend (Ipopt, NLopt) or the Riccati equation, then certified independently.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace concord::synthesis {

// form8: A P + P Aᵀ − 2 B Bᵀ < −Q (as printed).
// proof: Aᵀ P + P A − 2 P B Bᵀ P < −Q (what the proof uses with K = −Bᵀ P).
Eigen::MatrixXd ConditionMatrix(const std::string& form, const Eigen::MatrixXd& A,
                                const Eigen::MatrixXd& B, const Eigen::MatrixXd& P);
// The largest q with M(P) <= −q I, i.e. −λ_max(sym M(P)); negative: no Q > 0 is admitted.
double AdmittedQmin(const std::string& form, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                    const Eigen::MatrixXd& P);

struct SynthOptions {
  std::string form = "proof";          // form8 | proof
  std::string objective = "feasible";  // feasible | max-qmin | max-rate | min-trace | min-cond
  double qmin = 1.0;       // Q = qmin I (feasible, min-trace, min-cond); floor of λ_min(Q) (max-rate)
  std::optional<Eigen::MatrixXd> Q;  // a full Q instead of qmin I (feasible, min-trace, min-cond)
  double epsilon = 1e-6;   // margin of every strict inequality (> 0)
  bool normalise = false;  // max-qmin: with λ_max(P) <= 1
  std::string backend = "ipopt";       // ipopt | nlopt | care
  std::string algorithm = "slsqp";     // nlopt: slsqp | mma | cobyla
  std::string gain_convention = "paper";  // paper: K = −BᵀP; inverse: K = −BᵀP⁻¹
  double bound = 1e4;      // box on every variable; an optimum on it is reported unbounded
  double tolerance = 1e-10;
  int max_iterations = 3000;
  // Solve the per-axis block when the problem decouples exactly (AxisDecoupling); false: always
  // the full n x n problem. The answer is certified on the full P either way.
  bool decouple = true;
};

// Recomputed from P alone, independently of the solver that produced it.
struct Certificate {
  bool passed = false;
  std::string reason;              // why not, when !passed
  double p_asymmetry = 0.0;        // ‖P − Pᵀ‖_F / ‖P‖_F
  Eigen::VectorXd p_eigenvalues;   // of the symmetric part, ascending
  double condition_max_eig = 0.0;  // λ_max of sym(M(P) + Q): < 0 certifies the inequality
  double qmin_admitted = 0.0;      // the largest λ_min(Q) this P admits (AdmittedQmin)
  double rate = 0.0;               // η = qmin_admitted / λ_max(P) (Remark 2)
  double trace = 0.0, cond = 0.0;  // of P
  double riccati_residual = -1.0;  // care backend: relative residual of the equation
  // proof form: max Re λ(A − 2 B Bᵀ P), the closed loop of K = −BᵀP (R = I/2); < 0: Hurwitz.
  // NaN for form8 (its natural gain is −BᵀP⁻¹, see DESIGN.md).
  double closed_loop_abscissa = std::numeric_limits<double>::quiet_NaN();
};

struct AgentResult {
  int robot = 0;
  std::string status;   // optimal | feasible | infeasible | unbounded | failed
  std::string backend;  // ipopt | nlopt/<algorithm> | care
  std::string message;
  double objective = 0.0;           // the objective's value, certified (from P)
  std::optional<double> supremum;   // max-qmin or infeasible: the supremum of λ_min(Q) found
  std::string evidence;             // infeasible / unbounded: why
  Eigen::MatrixXd P, K, Gamma, Q;
  Certificate certificate;
  int iterations = 0;
  double wall_time_s = 0.0;
  std::string solver_status;
  SynthOptions options;
  int axis_copies = 1;  // > 1: solved as one block of size n / axis_copies (AxisDecoupling)
};

// Exact axis decoupling. With A = A1 ⊗ I_k, B Bᵀ = G1 ⊗ I_k and Q = Q1 ⊗ I_k (the state ordered
// (x, y, vx, vy): "interleaved"; or I_k ⊗ A1 etc. for (x, vx, y, vy)), the problem has an optimum
// P = P1 ⊗ I_k, and P1 solves the same problem for (A1, B1, Q1) with B1 B1ᵀ = G1: see the proof at
// AxisDecoupling in synthesis.cpp. Empty unless the structure holds exactly (entry by entry), for
// the largest such k >= 2.
struct AxisBlocks {
  int copies = 1;
  bool interleaved = true;
  Eigen::MatrixXd A1, B1, Q1;
  Eigen::MatrixXd Expand(const Eigen::MatrixXd& P1) const;  // P1 ⊗ I_k in the original ordering
};
std::optional<AxisBlocks> AxisDecoupling(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                         const Eigen::MatrixXd& Q);

// Throws std::invalid_argument for a backend that cannot handle the request (e.g. care with
// form8), a non-positive q or epsilon, or mismatched sizes. (A, B) must be stabilisable.
AgentResult SynthesizeAgent(int robot, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                            const SynthOptions& options);

// Certifies a given P for the form and the required Q (objective evaluated as in options).
Certificate Certify(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& P,
                    const Eigen::MatrixXd& Q, const SynthOptions& options);

// A bound valid for every P: for form8, with Aᵀ v = 0, vᵀ M(P) v = −2 vᵀ B Bᵀ v whatever P, so
// λ_min(Q) <= 2 λ_min(Vᵀ B Bᵀ V) over an orthonormal basis V of the left null space of A.
// Empty when A is nonsingular (no such bound).
std::optional<double> Form8NullSpaceBound(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B);

const std::vector<std::string>& ObjectiveNames();
const std::vector<std::string>& BackendNames();  // ipopt, nlopt, care
// Which objectives a backend handles for a form. backend: ipopt, care, nlopt (= nlopt/slsqp),
// nlopt/slsqp, nlopt/cobyla, nlopt/mma (never).
bool Supports(const std::string& backend, const std::string& form, const std::string& objective);
// What nlopt/cobyla takes, for messages: " (nlopt/cobyla: ...)".
std::string CobylaScope();
std::string SlsqpScope();  // likewise for nlopt/slsqp

}  // namespace concord::synthesis
