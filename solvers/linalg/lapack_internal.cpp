#include "solvers/linalg/lapack_internal.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string>
#include <vector>

#include "solvers/common/errors.h"

// Fortran LAPACK (reference 3.11, gfortran ABI): every argument by reference, LOGICAL is a 4-byte
// int, and each CHARACTER argument adds a hidden trailing length (size_t since gfortran 8). The
// lengths are passed explicitly: omitting them is undefined and has broken callers in practice.
extern "C" {
using ConcordLapackSelect2 = int (*)(const double* wr, const double* wi);

void dgees_(const char* jobvs, const char* sort, ConcordLapackSelect2 select, const int* n,
            double* a, const int* lda, int* sdim, double* wr, double* wi, double* vs,
            const int* ldvs, double* work, const int* lwork, int* bwork, int* info,
            std::size_t jobvs_len, std::size_t sort_len);

void dtrsyl_(const char* trana, const char* tranb, const int* isgn, const int* m, const int* n,
             const double* a, const int* lda, const double* b, const int* ldb, double* c,
             const int* ldc, double* scale, int* info, std::size_t trana_len,
             std::size_t tranb_len);

// dgees' SELECT: true for eigenvalues in the open left half-plane, which dgees moves to the top.
static int ConcordSelectOpenLeft(const double* wr, const double* /*wi*/) { return *wr < 0.0 ? 1 : 0; }
}

namespace concord::linalg::detail {

RealSchurResult RealSchur(const Eigen::Ref<const Eigen::MatrixXd>& a, SchurOrder order,
                          bool want_vectors) {
  RealSchurResult r;
  const int n = static_cast<int>(a.rows());
  r.t = a;  // contiguous column-major copy; dgees overwrites it with T
  r.eigenvalues.resize(n);
  if (n == 0) {
    if (want_vectors) r.u.resize(0, 0);
    return r;
  }
  if (want_vectors) r.u.setZero(n, n);
  double vs_dummy = 0.0;
  double* vs = want_vectors ? r.u.data() : &vs_dummy;
  const int ldvs = want_vectors ? n : 1;
  const char jobvs = want_vectors ? 'V' : 'N';
  const char sort = order == SchurOrder::kOpenLeftFirst ? 'S' : 'N';
  std::vector<double> wr(n), wi(n);
  std::vector<int> bwork(n);
  int sdim = 0, info = 0, lwork = -1;
  double query = 0.0;
  dgees_(&jobvs, &sort, &ConcordSelectOpenLeft, &n, r.t.data(), &n, &sdim, wr.data(), wi.data(), vs,
         &ldvs, &query, &lwork, bwork.data(), &info, 1, 1);
  lwork = std::max(3 * n, static_cast<int>(query));
  std::vector<double> work(static_cast<std::size_t>(lwork));
  dgees_(&jobvs, &sort, &ConcordSelectOpenLeft, &n, r.t.data(), &n, &sdim, wr.data(), wi.data(), vs,
         &ldvs, work.data(), &lwork, bwork.data(), &info, 1, 1);
  for (int i = 0; i < n; ++i) r.eigenvalues[i] = {wr[i], wi[i]};
  r.selected = sdim;
  r.info = info;
  return r;
}

SylvesterResult TriangularSylvester(char op1, char op2, const Eigen::MatrixXd& t1,
                                    const Eigen::MatrixXd& t2, const Eigen::MatrixXd& c) {
  SylvesterResult r;
  r.y = c;
  const int m = static_cast<int>(t1.rows());
  const int n = static_cast<int>(t2.rows());
  if (m == 0 || n == 0) return r;
  const int isgn = 1;
  dtrsyl_(&op1, &op2, &isgn, &m, &n, t1.data(), &m, t2.data(), &n, r.y.data(), &m, &r.scale,
          &r.info, 1, 1);
  // scale < 1 only guards against overflow; the caller sees non-finite entries if it was needed.
  if (r.scale != 1.0 && r.scale > 0.0) r.y /= r.scale;
  return r;
}

Eigen::VectorXcd Eigenvalues(const Eigen::Ref<const Eigen::MatrixXd>& a) {
  return RealSchur(a, SchurOrder::kNone, false).eigenvalues;
}

void RequireSquare(const char* routine, const char* name,
                   const Eigen::Ref<const Eigen::MatrixXd>& m) {
  if (m.rows() != m.cols()) throw DimensionError(routine, "", name, m.rows(), m.cols(), "a square matrix");
}

void RequireShape(const char* routine, const char* name, const Eigen::Ref<const Eigen::MatrixXd>& m,
                  Eigen::Index rows, Eigen::Index cols) {
  if (m.rows() != rows || m.cols() != cols) throw DimensionError(routine, "", name, m.rows(), m.cols(), rows, cols);
}

void RequireFinite(const char* routine, const char* name,
                   const Eigen::Ref<const Eigen::MatrixXd>& m) {
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i)
      if (!std::isfinite(m(i, j)))
        throw InputError(routine, name, "expected finite entries, found " + Sci(m(i, j)) + " at (" +
                                            std::to_string(i) + ", " + std::to_string(j) + ")");
}

std::string Sci(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}

double RelativeAsymmetry(const Eigen::Ref<const Eigen::MatrixXd>& m) {
  const double nrm = m.norm();
  return nrm > 0.0 ? (m - m.transpose()).norm() / nrm : 0.0;
}

}  // namespace concord::linalg::detail
