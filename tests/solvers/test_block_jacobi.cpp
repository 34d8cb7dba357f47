#define BOOST_TEST_MODULE solvers_block_jacobi
#include <boost/test/unit_test.hpp>

#include <Eigen/Dense>

#include <cmath>
#include <random>
#include <vector>

#include "solvers/common/errors.h"
#include "solvers/ode/block_jacobi.h"
#include "solvers/ode/integrator.h"

using namespace concord;
using namespace concord::ode;

namespace {

// A dense J with the given blocks interleaved in the state vector, in CSC form (every entry).
struct Csc {
  std::vector<int> colptr, rowind;
  std::vector<double> values;
};
Csc Dense(const Eigen::MatrixXd& J) {
  Csc c;
  c.colptr.push_back(0);
  for (int j = 0; j < J.cols(); ++j) {
    for (int i = 0; i < J.rows(); ++i) {
      c.rowind.push_back(i);
      c.values.push_back(J(i, j));
    }
    c.colptr.push_back(static_cast<int>(c.rowind.size()));
  }
  return c;
}

}  // namespace

// With J block diagonal (blocks not contiguous), the preconditioner's solve is the exact inverse
// of I - gamma*J; entries between blocks are dropped, so with them it inverts the block part only.
BOOST_AUTO_TEST_CASE(solves_the_block_diagonal_part_of_i_minus_gamma_j) {
  const int n = 11;
  const std::vector<int> block = {2, 0, 1, 2, 0, 1, 1, 2, 0, 0, 3};  // sizes 4, 3, 3, 1
  std::mt19937 rng(5);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd J(n, n), Jb = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      J(i, j) = 3.0 * normal(rng);
      if (block[i] == block[j]) Jb(i, j) = J(i, j);
    }
  const Csc c = Dense(J);
  BlockJacobi bj;
  bj.Build(n, c.colptr, c.rowind, block);
  BOOST_TEST(bj.blocks() == 4);
  BOOST_TEST(bj.largest_block() == 4);
  bj.Gather(c.values.data());
  const double gamma = 0.37;
  BOOST_REQUIRE(bj.Factor(gamma));
  Eigen::VectorXd r(n), z(n);
  for (int k = 0; k < n; ++k) r[k] = normal(rng);
  bj.Solve(r.data(), z.data());
  const Eigen::MatrixXd M = Eigen::MatrixXd::Identity(n, n) - gamma * Jb;
  BOOST_TEST((M * z - r).norm() <= 1e-12 * r.norm());
  // In place, and again with a new gamma from the same gathered blocks.
  BOOST_REQUIRE(bj.Factor(2.0 * gamma));
  Eigen::VectorXd w = r;
  bj.Solve(w.data(), w.data());
  const Eigen::MatrixXd M2 = Eigen::MatrixXd::Identity(n, n) - 2.0 * gamma * Jb;
  BOOST_TEST((M2 * w - r).norm() <= 1e-12 * r.norm());
}

BOOST_AUTO_TEST_CASE(needs_pivoting_and_reports_a_singular_block) {
  // Block 0 = states {0, 1}: I - J has a zero in its first pivot position, needs a row swap.
  Eigen::MatrixXd J(3, 3);
  J << 1.0, 2.0, 0.0,  //
      -1.0, 1.0, 0.0,  //
      0.0, 0.0, 1.0;
  const Csc c = Dense(J);
  BlockJacobi bj;
  bj.Build(3, c.colptr, c.rowind, {0, 0, 1});
  bj.Gather(c.values.data());
  BOOST_TEST(!bj.Factor(1.0));  // block 1: 1 - 1*1 = 0
  BOOST_REQUIRE(bj.Factor(0.5));
  const double r[3] = {1.0, 2.0, 3.0};
  double z[3];
  bj.Solve(r, z);
  const Eigen::MatrixXd M = Eigen::MatrixXd::Identity(3, 3) - 0.5 * J;
  const Eigen::Vector3d res = M * Eigen::Vector3d(z[0], z[1], z[2]) - Eigen::Vector3d(r[0], r[1], r[2]);
  BOOST_TEST(res.norm() <= 1e-14);
}

BOOST_AUTO_TEST_CASE(refuses_a_block_list_that_is_not_a_partition) {
  const Csc c = Dense(Eigen::MatrixXd::Identity(3, 3));
  BlockJacobi bj;
  BOOST_CHECK_THROW(bj.Build(3, c.colptr, c.rowind, {0, 1}), InputError);     // too short
  BOOST_CHECK_THROW(bj.Build(3, c.colptr, c.rowind, {0, 2, 2}), InputError);  // block 1 unused
  BOOST_CHECK_THROW(bj.Build(3, c.colptr, c.rowind, {0, -1, 1}), InputError);
}

// The option is checked against what the backend takes.
BOOST_AUTO_TEST_CASE(preconditioner_needs_an_iterative_linear_solver) {
  IntegratorOptions o;
  o.name = "cvode-bdf";
  o.preconditioner = Preconditioner::kBlockJacobi;
  o.linear_solver = "dense";
  BOOST_CHECK_THROW(CheckIntegratorOptions(o), InputError);
  o.linear_solver = "spgmr";
  BOOST_CHECK_NO_THROW(CheckIntegratorOptions(o));
  o.name = "dopri5";
  BOOST_CHECK_THROW(CheckIntegratorOptions(o), InputError);
  BOOST_TEST(ToString(Preconditioner::kBlockJacobi) == "block-jacobi");
  BOOST_TEST(ToString(Preconditioner::kNone) == "none");
}
