// Condition (8) on the given P_i, per robot, under the two forms of DESIGN.md ("Synthesis"):
//   form8: A P + P A^T - 2 B B^T < -Q (as printed);
//   proof: A^T P + P A - 2 P B B^T P < -Q (what the proof uses with K = -B^T P);
// and Theorem 1's lambda_min(Q) > 2 under each: reached by these P, and the supremum over every P.
#pragma once

#include <Eigen/Dense>

#include "studies/verify/checks/check.h"

namespace concord {

enum class LmiForm { kForm8, kProof };
constexpr LmiForm kLmiForms[] = {LmiForm::kForm8, LmiForm::kProof};  // the report's order
const char* ToString(LmiForm form);  // form8 | proof (the synthesis' names)

// The largest lambda_min(Q) the given P admits under form: -lambda_max of the symmetric part of
// the condition matrix (Q = 0); negative when it admits none.
double AdmittedQmin(LmiForm form, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& P);

CheckEntry LmiForm8Check();      // kEachLmiForm: a row for form8 only
CheckEntry LmiProofFormCheck();  // kEachLmiForm: a row for proof only
CheckEntry QminGt2Check();       // kEachLmiForm: a row per form

}  // namespace concord
