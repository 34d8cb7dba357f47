// The certificate of a P, recomputed from P alone, independently of the solver that produced it.
#pragma once

#include <Eigen/Dense>

#include "synthesis/options.h"

namespace concord::synthesis {

// Certifies P for the form and the required Q, with the objective's own conditions (a variable Q
// admitted at all, max-rate's floor, normalised max-qmin's λ_max(P) <= 1).
Certificate Certify(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& P,
                    const Eigen::MatrixXd& Q, const SynthOptions& options);

}  // namespace concord::synthesis
