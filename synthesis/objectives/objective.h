// An objective: what it adds beside P (its scalars), its cost in each formulation, and how its
// answer is read (its value from the certificate, what the certificate must show, what a run to
// the box means). The formulations add the scalars' variables and constraints; an objective only
// declares them. One file per objective in objectives/.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include <Eigen/Dense>

#include "solvers/nlp/nlp.h"
#include "synthesis/enums.h"
#include "synthesis/options.h"

namespace concord::synthesis {

// The scalars beside P. q: Q = q I with q a variable (else Q is the request's); t: λ_max(P) <= t;
// unit_upper: λ_max(P) <= 1 without a t (normalised max-qmin); s: λ_min(P) >= s (else ε).
struct Scalars {
  bool q = false, t = false, s = false;
  bool unit_upper = false;
  bool upper() const { return t || unit_upper; }
};

// Where P and the scalars sit in a formulation's x (-1: absent). P is vech(P) from p.
struct ScalarIndex {
  int n = 0;
  int p = 0, q = -1, t = -1, s = -1;
};

// A point of the eigenvalue formulation: P, its eigenvalues (ascending), and the admitted λ_min(Q).
struct EigenPoint {
  const Eigen::MatrixXd& P;
  const Eigen::VectorXd& eigenvalues;
  std::function<double()> admitted_qmin;  // computed on demand
  double lambda_min() const { return eigenvalues(0); }
  double lambda_max() const { return eigenvalues(eigenvalues.size() - 1); }
};

class ObjectivePiece {
 public:
  virtual ~ObjectivePiece() = default;
  virtual Objective id() const = 0;

  virtual Scalars Layout(const SynthOptions& o) const { return {}; }
  // With Layout().q: the least q allowed (max-rate: the floor); empty: none.
  virtual std::optional<double> QFloor(const SynthOptions& o) const { return std::nullopt; }
  // A constant cost (a feasibility problem): NLopt's algorithms stop at once on it.
  virtual bool ConstantCost() const { return false; }

  // The cost in each formulation.
  virtual std::shared_ptr<const nlp::CostTerm> SlackCost(const ScalarIndex& x) const = 0;
  virtual double MinorsCost(const nlp::ConstVectorRef& x, const ScalarIndex& at,
                            const std::function<Eigen::MatrixXd()>& P) const = 0;
  virtual double EigenvalueCost(const EigenPoint& e) const = 0;

  // The value of the objective at a certified P.
  virtual double Value(const Certificate& c) const = 0;
  // Why the certificate fails for this objective beyond P > 0 (empty: it passes); lambda_max of P.
  virtual std::string Unmet(const Certificate& c, const SynthOptions& o, double lambda_max) const;
  // False for a feasibility problem: a solved request is "feasible", not "optimal".
  virtual bool ClaimsOptimum() const { return true; }
  // The supremum of λ_min(Q) reported with a value (max-qmin: the value itself).
  virtual std::optional<double> Supremum(double value) const { return std::nullopt; }
  // A value that counts as having reached the box (max-rate has no variable for η).
  virtual bool BeyondBox(double value, double bound) const { return false; }

  // The q of Q = q I for the starting P (StartingP), and a change to that P.
  virtual double StartingQ(const Eigen::MatrixXd& Qreq) const;
  virtual void AdjustStart(Eigen::MatrixXd& P0, const SynthOptions& o) const {}
  // Start from the backend's own max-qmin answer on the same block, where the form is convex in
  // P: gradient backends (Cholesky slacks) and derivative-free ones on small blocks (minors).
  virtual bool OwnStart(bool gradient, bool minors) const { return minors; }
};

// The objective an Objective names.
const ObjectivePiece& ObjectiveOf(Objective objective);

// The built-in objectives, one file each (one static instance each).
const ObjectivePiece& FeasibleObjective();  // objectives/feasible.cpp
const ObjectivePiece& MaxQminObjective();   // objectives/max_qmin.cpp
const ObjectivePiece& MaxRateObjective();   // objectives/max_rate.cpp
const ObjectivePiece& MinTraceObjective();  // objectives/min_trace.cpp
const ObjectivePiece& MinCondObjective();   // objectives/min_cond.cpp

// The cost c x_a / x_b with exact derivatives (max-rate −q/t, min-cond t/s).
std::shared_ptr<const nlp::CostTerm> RatioCost(const std::string& name, int a, int b, double c);
// tr P in vech variables from first.
std::shared_ptr<const nlp::CostTerm> TraceCost(const std::string& name, int n, int first);
// The certificate's verdict on a variable Q = q I: some Q > 0 is admitted (empty) or why not.
std::string UnmetQLevel(const Certificate& c);

}  // namespace concord::synthesis
