// The formulations: one nlp::Problem per request, composed from the pieces (ifopt's variable
// sets, constraint sets and cost terms): P > 0 with its margin, the form's condition, the scalars
// the objective declares (a variable q of Q = q I, bounds on λ_max(P) and λ_min(P)) and the
// objective's cost. Three ways to write the same matrix inequalities:
//   Cholesky slacks (gradient backends): P − s I = L Lᵀ, −M(P) − Q − ε I = S Sᵀ, t I − P = W Wᵀ;
//   minors (derivative-free, blocks of size <= 2): the 2x2 minors of each of those matrices >= 0;
//   eigenvalues (derivative-free, larger blocks): their eigenvalues >= 0, P = T (I + Z) Tᵀ.
#pragma once

#include <functional>
#include <vector>

#include <Eigen/Dense>

#include "solvers/nlp/nlp.h"
#include "synthesis/forms/form.h"
#include "synthesis/objectives/objective.h"
#include "synthesis/options.h"

namespace concord::synthesis {

enum class FormulationKind { kCholeskySlacks, kMinors, kEigenvalue };

// What every formulation is built from. Q: the request's Q (unused when the objective's Q is a
// variable).
struct FormulationInput {
  const Eigen::MatrixXd& A;
  const Eigen::MatrixXd& B;
  const Eigen::MatrixXd& Q;
  const ConditionForm& form;
  const ObjectivePiece& objective;
  const SynthOptions& options;
};

struct Formulation {
  FormulationKind kind = FormulationKind::kCholeskySlacks;
  nlp::Problem problem;
  std::function<Eigen::MatrixXd(const Eigen::VectorXd& x)> P;  // P at a point of problem
  std::vector<double> initial_step;                            // NLopt's first steps (empty: its default)
};

// Variables P, L | S | q | W, t | s (the ones the objective declares), started from P0 with every
// slack consistent where it can be.
Formulation BuildCholeskySlacks(const FormulationInput& in, const Eigen::MatrixXd& P0);
// Variables vech(P), q, t, s; from P = I, or from start (with q, t and s consistent with it).
Formulation BuildMinors(const FormulationInput& in, const Eigen::MatrixXd* start = nullptr);
// Variables vech(Z) with P = I + Z, from Z = 0.
Formulation BuildEigenvalue(const FormulationInput& in);

}  // namespace concord::synthesis
