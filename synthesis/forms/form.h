// A condition form: the matrix inequality M(P) < −Q that P must satisfy (DESIGN.md,
// "Synthesis"), with what each formulation and the driver need to know about it. The formulations
// assemble the problem; a form only says what M(P) is, numerically and in the variables of P,
// and what holds for it (where to start, where the problem is convex, what is known without a
// solver). One file per form: forms/form8.cpp, forms/proof.cpp.
#pragma once

#include <optional>
#include <string>

#include <Eigen/Dense>

#include "synthesis/enums.h"
#include "synthesis/options.h"
#include "synthesis/poly.h"

namespace concord::synthesis {

// An answer decided without a solver (the proof form's unbounded objectives).
struct AnalyticAnswer {
  Status status = Status::kUnbounded;
  double objective = 0.0;
  std::optional<double> supremum;
  std::string evidence;
};

class ConditionForm {
 public:
  virtual ~ConditionForm() = default;
  virtual Form id() const = 0;

  // M(P) numerically, and in the variables of P (entries of degree <= 2).
  virtual Eigen::MatrixXd Matrix(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                 const Eigen::MatrixXd& P) const = 0;
  virtual PolyMatrix Matrix(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const PolyMatrix& P) const = 0;
  // The largest q with M(P) <= −q I, i.e. −λ_max(sym M(P)); negative: no Q > 0 is admitted.
  double AdmittedQmin(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& P) const;

  // A P to start the gradient backends from, for Q = q I.
  virtual Eigen::MatrixXd StartingP(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double q) const = 0;
  // Convex in P: the gradient backends may solve the per-axis block and start from their own
  // max-qmin answer. (Both forms are convex in some variable, see AxisDecoupling; only this one
  // matters to a solver working in P.)
  virtual bool ConvexInP() const = 0;
  // max Re λ of the closed loop of the form's own gain; NaN where the certificate has none.
  virtual double ClosedLoopAbscissa(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                    const Eigen::MatrixXd& P) const;
  // A bound on λ_min(Q) valid for every P; empty when none is known.
  virtual std::optional<double> QminBound(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) const;
  // The answer to the request when it is known without a solver; empty otherwise.
  virtual std::optional<AnalyticAnswer> Analytic(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                                 const SynthOptions& o) const;
};

// The form a Form names (one static instance each).
const ConditionForm& FormOf(Form form);

// M(P) and AdmittedQmin of the form, for callers that hold only the name.
Eigen::MatrixXd ConditionMatrix(Form form, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                const Eigen::MatrixXd& P);
double AdmittedQmin(Form form, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& P);

}  // namespace concord::synthesis
