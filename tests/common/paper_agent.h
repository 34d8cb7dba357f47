// The paper's agent model written out in the tests, independent of concord's: states (p_x, p_y,
// v_x, v_y), p' = v, m v' = -v + u (unit damping), so A and B depend on the mass alone.
#pragma once

#include <Eigen/Dense>

namespace concord_test {

inline Eigen::Matrix4d PaperA(double mass) {
  Eigen::Matrix4d a = Eigen::Matrix4d::Zero();
  a(0, 2) = a(1, 3) = 1.0;
  a(2, 2) = a(3, 3) = -1.0 / mass;
  return a;
}

inline Eigen::Matrix<double, 4, 2> PaperB(double mass) {
  Eigen::Matrix<double, 4, 2> b = Eigen::Matrix<double, 4, 2>::Zero();
  b(2, 0) = b(3, 1) = 1.0 / mass;
  return b;
}

}  // namespace concord_test
