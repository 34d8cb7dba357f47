#include "lib/theorem1/eq14_step_norm.h"

#include "solvers/linalg/certificates.h"

namespace concord {

double Step14Norm(const Eigen::VectorXd& c_plus_w, const Eigen::VectorXd& c_minus_gamma1, const Eigen::MatrixXd& H) {
  const Eigen::MatrixXd cw = c_plus_w.asDiagonal(), cg = c_minus_gamma1.asDiagonal();
  return linalg::SpectralNorm(cw * H + cg * H * H);
}

}  // namespace concord
