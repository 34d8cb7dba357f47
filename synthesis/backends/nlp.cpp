// The NLP backends (Ipopt; NLopt's SLSQP and COBYLA; MMA registered but refused): plan the
// problem (the per-axis block where it decouples exactly, the start), build the formulation the
// backend needs from the form and objective pieces, solve, and read the answer through the
// certificate. Which requests each takes, and why: docs/synthesis.md.
#include <algorithm>
#include <cmath>
#include <optional>

#include <fmt/format.h>

#include "solvers/common/errors.h"
#include "solvers/linalg/certificates.h"
#include "solvers/nlp/solver.h"
#include "synthesis/axis_decoupling.h"
#include "synthesis/backends/backend.h"
#include "synthesis/certify.h"
#include "synthesis/formulations/formulation.h"
#include "synthesis/synthesis.h"

namespace concord::synthesis {

namespace {

struct NlpTraits {
  std::string solver;     // nlp::MakeSolver's name
  std::string algorithm;  // NLopt's; empty for Ipopt
  bool derivative_free = false;
  // NLopt's algorithms stop at their first iterate on a constant cost (ftol_rel is met at once),
  // before the equalities hold: a feasibility problem is given the min-trace cost, and any
  // certified point answers "feasible".
  bool constant_cost_stops = false;
};

// The problem as solved: the per-axis block where the request decouples exactly, and its start.
struct Plan {
  std::optional<AxisBlocks> axes;
  Eigen::MatrixXd A, B, Q, P0;
  FormulationKind kind = FormulationKind::kCholeskySlacks;
  bool own_start = false;
};

// The backend's own max-qmin answer on the block, when it meets the request with room: a better
// start than the Riccati one (docs/synthesis.md, "Starting points").
void TryOwnStart(const AgentRequest& q, Plan& p) {
  const SynthOptions& o = q.options;
  SynthOptions pre = o;
  pre.objective = Objective::kMaxQmin;
  pre.normalise = false;
  pre.decouple = false;
  pre.Q.reset();
  const AgentResult sup = SynthesizeAgent(q.robot, p.A, p.B, pre);
  const double need = q.objective.Layout(o).q ? o.qmin : linalg::MaxEigSym(p.Q) + 2 * o.epsilon;
  if (sup.certificate.passed && sup.P.size() && sup.objective > need) {
    p.P0 = sup.P;
    p.own_start = true;
  }
}

// The gradient backends use the block only where the form is convex in P: from the block's
// Riccati start Ipopt stopped at a spurious stationary point of the proof form (docs/synthesis.md).
Plan MakePlan(const AgentRequest& q, const NlpTraits& t) {
  const SynthOptions& o = q.options;
  Plan p;
  if (o.decouple && (t.derivative_free || q.form.ConvexInP())) p.axes = AxisDecoupling(q.A, q.B, q.Q);
  p.A = p.axes ? p.axes->A1 : q.A;
  p.B = p.axes ? p.axes->B1 : q.B;
  p.Q = p.axes ? p.axes->Q1 : q.Q;
  p.kind = !t.derivative_free ? FormulationKind::kCholeskySlacks
           : p.A.rows() <= 2  ? FormulationKind::kMinors
                              : FormulationKind::kEigenvalue;
  p.P0 = q.form.StartingP(p.A, p.B, q.objective.StartingQ(q.Q));
  q.objective.AdjustStart(p.P0, o);
  const bool gradient = p.kind == FormulationKind::kCholeskySlacks, minors = p.kind == FormulationKind::kMinors;
  if (q.form.ConvexInP() && q.objective.OwnStart(gradient, minors)) TryOwnStart(q, p);
  return p;
}

Formulation Build(const AgentRequest& q, const NlpTraits& t, const Plan& p) {
  const ObjectivePiece& objective =
      t.constant_cost_stops && q.objective.ConstantCost() ? ObjectiveOf(Objective::kMinTrace) : q.objective;
  const FormulationInput in{p.A, p.B, p.Q, q.form, objective, q.options};
  switch (p.kind) {
    case FormulationKind::kMinors: return BuildMinors(in, p.own_start ? &p.P0 : nullptr);
    case FormulationKind::kEigenvalue: return BuildEigenvalue(in);
    case FormulationKind::kCholeskySlacks: break;
  }
  return BuildCholeskySlacks(in, p.P0);
}

// COBYLA's trust region only shrinks: restart from its own answer with steps of a tenth of each
// variable until the cost settles.
void Restart(const nlp::Solver& solver, const Formulation& f, nlp::SolverOptions so, nlp::SolveResult& s) {
  int evaluations = s.iterations;
  for (int k = 0; k < 10 && s.x.allFinite(); ++k) {
    nlp::Problem again = f.problem;
    again.SetInitialValues(s.x.cwiseMax(again.VariableLower()).cwiseMin(again.VariableUpper()));
    const double scale = std::max(s.x.cwiseAbs().maxCoeff(), 1e-12);
    so.initial_step.assign(s.x.size(), 0.0);
    for (int i = 0; i < s.x.size(); ++i) so.initial_step[i] = 0.1 * std::max(std::abs(s.x(i)), 1e-3 * scale);
    nlp::SolveResult next = solver.Solve(again, so);
    evaluations += next.iterations;
    if (!(next.constraint_violation <= so.constraint_tolerance) ||
        !(next.objective <= s.objective + 1e-12 * std::abs(s.objective)))
      break;
    const double change = std::abs(next.objective - s.objective) / std::max(std::abs(s.objective), 1e-300);
    s = std::move(next);
    if (change < 1e-12) break;
  }
  s.iterations = evaluations;
}

nlp::SolveResult Solve(const AgentRequest& q, const NlpTraits& t, const Formulation& f) {
  nlp::SolverOptions so;
  so.tolerance = q.options.tolerance;
  so.constraint_tolerance = 1e-8;
  so.max_iterations = t.derivative_free ? std::max(q.options.max_iterations, 20000) : q.options.max_iterations;
  if (!t.algorithm.empty()) so.algorithm = t.algorithm;
  so.initial_step = f.initial_step;
  const auto solver = nlp::MakeSolver(t.solver);
  nlp::SolveResult s = solver->Solve(f.problem, so);
  if (f.kind == FormulationKind::kMinors) Restart(*solver, f, so, s);
  return s;
}

// Not certified: is the request reachable at all? Compared with the supremum of λ_min(Q).
void InfeasibilityEvidence(const AgentRequest& q, AgentResult& r) {
  const SynthOptions& o = q.options;
  const double qreq = linalg::MinEigSym(q.Q);
  const std::optional<double> bound = q.form.QminBound(q.A, q.B);
  SynthOptions sup = o;
  sup.objective = Objective::kMaxQmin;
  if (!Supports(r.backend, o.form, Objective::kMaxQmin)) sup.backend = "ipopt";  // evidence only
  const AgentResult best = SynthesizeAgent(q.robot, q.A, q.B, sup);
  if (best.supremum) r.supremum = *best.supremum;
  if (bound && qreq >= *bound) {
    r.status = Status::kInfeasible;
    r.supremum = r.supremum ? std::min(*r.supremum, *bound) : *bound;
    r.evidence = fmt::format(
        "for every P, v^T M(P) v = -2 v^T B B^T v on the left null space of A (A^T v = 0), so "
        "lambda_min(Q) <= {:.9g} < {:.9g} requested", *bound, qreq);
  } else if (best.supremum && std::isfinite(*best.supremum) && qreq > *best.supremum * (1 + 1e-6)) {
    r.status = Status::kInfeasible;
    r.evidence = fmt::format("max-qmin reaches lambda_min(Q) = {:.9g} < {:.9g} requested", *best.supremum, qreq);
  }
}

// An optimum on the box: the objective runs away (max-qmin, max-rate: unbounded) or its value is
// a limit approached as P grows (the others: feasible, not attained).
void OnTheBox(const AgentRequest& q, AgentResult& r) {
  const double bound = q.options.bound;
  if (q.objective.Layout(q.options).q) {
    r.status = Status::kUnbounded;
    r.evidence = fmt::format("the optimum reached the variable bound {:g} with objective {:.6g} and growing", bound,
                             r.objective);
    r.supremum = q.objective.Supremum(INFINITY);
    return;
  }
  r.status = Status::kFeasible;
  r.evidence = fmt::format("not attained: the solution reached the variable bound {:g}; the {} value {:.6g} is "
                           "approached as P grows, so it is a limit, not an optimum", bound, q.options.objective, r.objective);
}

// Status, message and evidence from the certificate and the solver's answer.
void Classify(const AgentRequest& q, const Plan& p, const nlp::SolveResult& s, AgentResult& r) {
  double top = 0.0;
  for (int k = 0; k < s.x.size(); ++k) top = std::max(top, std::abs(s.x(k)));
  const double bound = q.options.bound;
  const bool on_box = s.x.size() && (top >= 0.99 * bound || r.P.cwiseAbs().maxCoeff() >= 0.99 * bound ||
                                     q.objective.BeyondBox(r.objective, bound));
  if (r.certificate.passed && on_box) return OnTheBox(q, r);
  if (r.certificate.passed && s.feasible()) {
    r.status = s.optimal() && q.objective.ClaimsOptimum() ? Status::kOptimal : Status::kFeasible;
    if (!s.optimal()) r.message = s.message;
    if (p.kind == FormulationKind::kEigenvalue && r.status == Status::kOptimal) {
      const int ns = static_cast<int>(p.A.rows());
      r.status = Status::kFeasible;
      r.message = fmt::format("{} on a {}x{} block (no exact decoupling into blocks of size <= 2): the "
                              "eigenvalue formulation does not reach the optimum reliably, so this certified P is "
                              "not claimed optimal", r.backend, ns, ns);
    }
    r.supremum = q.objective.Supremum(r.objective);
    return;
  }
  if (r.certificate.passed) {  // the solver stopped short, but the point is certified
    r.status = Status::kFeasible;
    r.message = "solver: " + s.message + "; the returned P passes the certificate";
    return;
  }
  r.message = "solver: " + ToString(s.status) + (s.message.empty() ? "" : " (" + s.message + ")") +
              "; certificate: " + r.certificate.reason;
  r.status = Status::kFailed;
  if (!q.objective.Layout(q.options).q) InfeasibilityEvidence(q, r);
}

AgentResult SolveByNlp(const AgentRequest& q, const NlpTraits& t, const std::string& name) {
  const Plan p = MakePlan(q, t);
  const Formulation f = Build(q, t, p);
  const nlp::SolveResult s = Solve(q, t, f);
  AgentResult r;
  r.backend = name;
  r.axis_copies = p.axes ? p.axes->copies : 1;
  r.iterations = s.iterations;
  r.solver_status = s.solver_status;
  r.P = p.axes ? p.axes->Expand(f.P(s.x)) : f.P(s.x);
  const int n = static_cast<int>(q.A.rows());
  const double qa = q.form.AdmittedQmin(q.A, q.B, r.P);
  r.Q = q.objective.Layout(q.options).q ? Eigen::MatrixXd(std::max(qa, 0.0) * Eigen::MatrixXd::Identity(n, n)) : q.Q;
  r.certificate = Certify(q.A, q.B, r.P, r.Q, q.options);
  r.objective = q.objective.Value(r.certificate);
  Classify(q, p, s, r);
  return r;
}

std::string Unavailable(const std::string& solver) {
  try {
    return nlp::MakeSolver(solver)->enabled() ? "" : "this backend is not usable in this build";
  } catch (const InputError& e) {  // an unknown name, or a backend not compiled in
    return e.what();
  }
}

// Measured on the paper's five robots (tests/synthesis, backends_agree_on_the_paper_robots, and
// docs/synthesis.md): what each NLopt algorithm reaches to the agreement bar.
bool CobylaSupports(Form form, Objective objective) {
  return !(form == Form::kProof && objective == Objective::kMinCond);
}

bool SlsqpSupports(Form form, Objective objective) {
  if (objective == Objective::kMinCond) return false;
  if (form == Form::kForm8) return objective != Objective::kMaxRate;
  return objective != Objective::kMaxQmin;  // normalised misses 1e-6 (unnormalised is analytic)
}

}  // namespace

SynthBackend IpoptBackend() {
  SynthBackend b;
  b.name = b.family = "ipopt";
  b.summary = "Ipopt (interior point, exact derivatives) on the Cholesky-slack formulation; every form and objective";
  b.kind = BackendKind::kGradient;
  b.supports = [](Form, Objective) { return true; };
  b.unavailable = [] { return Unavailable("ipopt"); };
  const NlpTraits t{"ipopt", "", false, false};
  b.solve = [t](const AgentRequest& q) { return SolveByNlp(q, t, "ipopt"); };
  return b;
}

SynthBackend NloptBackend(const std::string& algorithm) {
  SynthBackend b;
  b.name = BackendName("nlopt", algorithm);
  b.family = "nlopt";
  b.algorithm = algorithm;
  b.unavailable = [] { return Unavailable("nlopt"); };
  const NlpTraits t{"nlopt", algorithm, algorithm == "cobyla", true};
  b.kind = t.derivative_free ? BackendKind::kDerivativeFree : BackendKind::kGradient;
  b.solve = [t, name = b.name](const AgentRequest& q) { return SolveByNlp(q, t, name); };
  if (algorithm == "slsqp") {
    b.summary = "NLopt SLSQP on the Cholesky-slack formulation; not min-cond, form8 max-rate, proof max-qmin";
    b.supports = SlsqpSupports;
    b.scope = " (nlopt/slsqp does not reach the certified optimum to 1e-6 for min-cond, form8 max-rate and proof "
              "max-qmin; use --backend ipopt)";
  } else if (algorithm == "cobyla") {
    b.summary = "NLopt COBYLA (derivative-free) on the minor or eigenvalue formulation; not proof min-cond";
    b.supports = CobylaSupports;
    b.scope = " (nlopt/cobyla takes every objective but proof min-cond, whose infimum is approached only as P grows "
              "without bound, which COBYLA's shrinking trust region does not follow to 1e-4; use --backend ipopt)";
  } else {
    b.summary = "NLopt MMA: refused (no equality constraints; the eigenvalue form is not smooth)";
    b.supports = [](Form, Objective) { return false; };
    b.refusal = "MMA takes no equality constraints (the Cholesky-slack form of the matrix inequalities) and their "
                "eigenvalue form is not smooth: use slsqp, or ipopt";
  }
  return b;
}

}  // namespace concord::synthesis
