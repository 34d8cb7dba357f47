#include "synthesis/forms/form.h"

#include <limits>

#include "solvers/common/errors.h"
#include "solvers/linalg/certificates.h"
#include "synthesis/forms/form8.h"
#include "synthesis/forms/proof.h"

namespace concord::synthesis {

double ConditionForm::AdmittedQmin(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                   const Eigen::MatrixXd& P) const {
  return -linalg::MaxEigSym(Matrix(A, B, P));
}

double ConditionForm::ClosedLoopAbscissa(const Eigen::MatrixXd&, const Eigen::MatrixXd&,
                                         const Eigen::MatrixXd&) const {
  return std::numeric_limits<double>::quiet_NaN();
}

std::optional<double> ConditionForm::QminBound(const Eigen::MatrixXd&, const Eigen::MatrixXd&) const {
  return std::nullopt;
}

std::optional<AnalyticAnswer> ConditionForm::Analytic(const Eigen::MatrixXd&, const Eigen::MatrixXd&,
                                                      const SynthOptions&) const {
  return std::nullopt;
}

const ConditionForm& FormOf(Form form) {
  static const Form8Form form8;
  static const ProofForm proof;
  switch (form) {
    case Form::kForm8: return form8;
    case Form::kProof: return proof;
  }
  CONCORD_THROW_UNLESS(false, "unknown Form");
}

Eigen::MatrixXd ConditionMatrix(Form form, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                const Eigen::MatrixXd& P) {
  return FormOf(form).Matrix(A, B, P);
}

double AdmittedQmin(Form form, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& P) {
  return FormOf(form).AdmittedQmin(A, B, P);
}

}  // namespace concord::synthesis
