#define BOOST_TEST_MODULE solvers_integrators
#include <boost/test/unit_test.hpp>
#include <boost/test/data/monomorphic.hpp>
#include <boost/test/data/test_case.hpp>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "solvers/common/errors.h"
#include "solvers/ode/integrator.h"

namespace bdata = boost::unit_test::data;
using concord::ode::IntegrationResult;
using concord::ode::IntegratorOptions;
using concord::ode::IntegratorStatus;
using concord::ode::MakeIntegrator;
using concord::ode::OdeSystem;
using concord::ode::ToString;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

// "name" or "name/linear_solver".
IntegratorOptions OptionsFor(const std::string& spec) {
  IntegratorOptions o;
  const auto slash = spec.find('/');
  o.name = spec.substr(0, slash);
  if (slash != std::string::npos) o.linear_solver = spec.substr(slash + 1);
  return o;
}

// ---- The linear test system y' = M y + c_k (piece k active on segment k), q' = (y0^2, |y1|) ----

// stiff_damping: damping of the last oscillator (10: mildly stiff; 1e5: stiff).
MatrixXd TestMatrix(double stiff_damping = 10.0) {
  const int n = 8;
  MatrixXd m = MatrixXd::Zero(n, n);
  // Four damped oscillators (the last one fast), lightly and asymmetrically coupled.
  const double damping[4] = {0.3, 0.5, 0.8, stiff_damping};
  const double freq[4] = {1.0, 2.0, 3.0, 0.5};
  for (int b = 0; b < 4; ++b) {
    m(2 * b, 2 * b) = -damping[b];
    m(2 * b + 1, 2 * b + 1) = -damping[b];
    m(2 * b, 2 * b + 1) = freq[b];
    m(2 * b + 1, 2 * b) = -freq[b];
  }
  // Stiff variant: a strong one-way coupling inside the fast block makes the Jacobian far from
  // its transpose where it matters.
  if (stiff_damping > 1e3) m(7, 6) += 0.8 * stiff_damping;
  m(2, 0) = 0.2;
  m(4, 3) = 0.15;
  m(6, 4) = 0.1;
  m(0, 7) = 0.05;
  return m;
}

VectorXd TestForcing(int piece) {
  VectorXd c(8);
  // Block 0 settles near (1, 2), so y1 stays positive and q1 = int |y1| = int y1 is exact.
  c << -1.7, 1.6, 0.5, -1.0, 0.3, 0.2, -0.4, 1.0;
  // Piecewise constant forcing: each piece scales and shifts it differently.
  const double scale[5] = {1.0, 1.3, 0.8, 1.2, 0.9};
  VectorXd shift = VectorXd::Zero(8);
  shift(3) = -0.2 * piece;
  shift(5) = 0.1 * piece;
  return scale[piece % 5] * c + shift;
}

VectorXd TestInitialState() {
  VectorXd y(8);
  y << 1.0, 1.5, 0.0, 0.5, -0.5, 0.2, 0.1, 0.0;
  return y;
}

class LinearTestSystem : public OdeSystem {
 public:
  explicit LinearTestSystem(double stiff_damping = 10.0) : m_(TestMatrix(stiff_damping)) {
    for (int j = 0; j < 8; ++j) {
      colptr_.push_back(static_cast<int>(rowind_.size()));
      for (int i = 0; i < 8; ++i) {
        if (m_(i, j) != 0.0) rowind_.push_back(i);
      }
    }
    colptr_.push_back(static_cast<int>(rowind_.size()));
  }

  // Breakpoints the system really has, what it reports (may be messy), resets at breakpoints.
  std::vector<double> true_breakpoints;
  std::vector<double> reported_breakpoints;
  std::map<double, std::pair<int, double>> resets;  // at t: y[i] = v
  double fail_after = std::numeric_limits<double>::infinity();
  // How evaluations past fail_after fail: 0: Rhs returns false, 1: Rhs returns NaN (and true),
  // 2: QuadratureRhs returns false.
  int fail_mode = 0;
  bool provide_jacobian = true;

  // Observations.
  long rhs_calls = 0;
  long jac_calls = 0;
  std::vector<std::pair<double, double>> segments;
  std::vector<double> step_times;
  std::vector<double> breakpoint_calls;
  bool evaluated_outside_segment = false;

  int StateSize() const override { return 8; }
  int QuadratureSize() const override { return 2; }
  std::vector<double> Breakpoints(double, double) const override { return reported_breakpoints; }
  void BeginSegment(double ta, double tb) override {
    segments.emplace_back(ta, tb);
    ta_ = ta;
    tb_ = tb;
    // The piece is decided from the segment, never from t at a boundary.
    const double mid = 0.5 * (ta + tb);
    piece_ = static_cast<int>(
        std::upper_bound(true_breakpoints.begin(), true_breakpoints.end(), mid) -
        true_breakpoints.begin());
    c_ = TestForcing(piece_);
  }
  void AtBreakpoint(double t, double* y) override {
    breakpoint_calls.push_back(t);
    auto it = resets.find(t);
    if (it != resets.end()) y[it->second.first] = it->second.second;
  }
  bool Rhs(double t, const double* y, double* ydot) override {
    ++rhs_calls;
    const double tol = 1e-12 * std::max(1.0, std::fabs(t));
    if (t < ta_ - tol || t > tb_ + tol) evaluated_outside_segment = true;
    Eigen::Map<VectorXd> out(ydot, 8);
    out.noalias() = m_ * Eigen::Map<const VectorXd>(y, 8);
    out += c_;
    if (t > fail_after && fail_mode == 0) return false;
    if (t > fail_after && fail_mode == 1) out(5) = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  bool QuadratureRhs(double t, const double* y, double* qdot) override {
    if (t > fail_after && fail_mode == 2) return false;
    qdot[0] = y[0] * y[0];
    qdot[1] = std::fabs(y[1]);
    return true;
  }
  bool HasJacobian() const override { return provide_jacobian; }
  void JacobianPattern(std::vector<int>& colptr, std::vector<int>& rowind) const override {
    colptr = colptr_;
    rowind = rowind_;
  }
  bool Jacobian(double, const double*, double* values) override {
    ++jac_calls;
    for (int j = 0; j < 8; ++j) {
      for (int k = colptr_[j]; k < colptr_[j + 1]; ++k) values[k] = m_(rowind_[k], j);
    }
    return true;
  }
  void OnStep(double t, const double*) override { step_times.push_back(t); }

 private:
  MatrixXd m_;
  VectorXd c_ = TestForcing(0);
  int piece_ = 0;
  double ta_ = 0.0, tb_ = 0.0;
  std::vector<int> colptr_, rowind_;
};

// Exact solution of the piecewise linear system via matrix exponentials of the augmented system
// z = [y; 1], z' = A_k z. q0 = int (e0'z)^2 comes from Van Loan's block exponential
// exp([[-A', e0 e0'], [0, A]] t), q1 = int y1 (y1 > 0 is checked) from exp([[A, I], [0, 0]] t).
struct ExactState {
  VectorXd y;
  double q0 = 0.0;
  double q1 = 0.0;
};

// One sub-interval of length tau <= 0.25: short enough that exp(-A' tau) in Van Loan's block stays
// moderate (the fast mode makes it grow like exp(10 tau)) and the product below loses nothing.
ExactState PropagateShort(const MatrixXd& aug, const VectorXd& z, double tau) {
  const int a = static_cast<int>(aug.rows());
  MatrixXd vl = MatrixXd::Zero(2 * a, 2 * a);
  vl.topLeftCorner(a, a) = -aug.transpose();
  vl(0, a) = 1.0;  // e0 e0' in the top-right block
  vl.bottomRightCorner(a, a) = aug;
  const MatrixXd x = (vl * tau).exp();
  const MatrixXd gram = x.bottomRightCorner(a, a).transpose() * x.topRightCorner(a, a);
  MatrixXd in = MatrixXd::Zero(2 * a, 2 * a);
  in.topLeftCorner(a, a) = aug;
  in.topRightCorner(a, a) = MatrixXd::Identity(a, a);
  const MatrixXd e = (in * tau).exp();
  ExactState s;
  s.y = e.topLeftCorner(a, a) * z;  // augmented [y; 1] here
  s.q0 = z.dot(gram * z);
  s.q1 = (e.topRightCorner(a, a) * z)(1);
  return s;
}

ExactState Propagate(const MatrixXd& m, const VectorXd& c, const VectorXd& y, double tau) {
  const int n = static_cast<int>(m.rows());
  MatrixXd aug = MatrixXd::Zero(n + 1, n + 1);
  aug.topLeftCorner(n, n) = m;
  aug.topRightCorner(n, 1) = c;
  VectorXd z(n + 1);
  z << y, 1.0;
  ExactState total;
  const int pieces = std::max(1, static_cast<int>(std::ceil(tau / 0.25)));
  for (int i = 0; i < pieces; ++i) {
    const ExactState s = PropagateShort(aug, z, tau / pieces);
    z = s.y;
    total.q0 += s.q0;
    total.q1 += s.q1;
  }
  total.y = z.head(n);
  return total;
}

class ExactSolution {
 public:
  // ends: t0, the true breakpoints, t1; resets applied at the breakpoints.
  ExactSolution(std::vector<double> ends, const std::map<double, std::pair<int, double>>& resets)
      : ends_(std::move(ends)), m_(TestMatrix()) {
    ExactState s;
    s.y = TestInitialState();
    for (std::size_t k = 0; k + 1 < ends_.size(); ++k) {
      starts_.push_back(s);
      ExactState e = Propagate(m_, TestForcing(static_cast<int>(k)), s.y, ends_[k + 1] - ends_[k]);
      s.y = e.y;
      s.q0 += e.q0;
      s.q1 += e.q1;
      auto it = resets.find(ends_[k + 1]);
      if (it != resets.end()) s.y(it->second.first) = it->second.second;
    }
  }
  // At a breakpoint: the state at the end of the segment ending there (before any reset).
  ExactState At(double t) const {
    std::size_t k = 0;
    while (k + 2 < ends_.size() && t > ends_[k + 1]) ++k;
    const ExactState& s = starts_[k];
    ExactState e = Propagate(m_, TestForcing(static_cast<int>(k)), s.y, t - ends_[k]);
    e.q0 += s.q0;
    e.q1 += s.q1;
    return e;
  }

 private:
  std::vector<double> ends_;
  MatrixXd m_;
  std::vector<ExactState> starts_;
};

struct Recorded {
  std::vector<double> t;
  std::vector<VectorXd> y;
  std::vector<VectorXd> q;
};

concord::ode::OutputFn Recorder(Recorded& r, int n, int nq) {
  return [&r, n, nq](double t, const double* y, const double* q) {
    r.t.push_back(t);
    r.y.emplace_back(Eigen::Map<const VectorXd>(y, n));
    r.q.emplace_back(Eigen::Map<const VectorXd>(q, nq));
  };
}

std::vector<double> ToStd(const VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

// Worst relative error over the outputs: state in the max norm relative to its size, each
// quadrature relative to its own size.
double MaxRelativeError(const Recorded& r, const ExactSolution& exact) {
  double worst = 0.0;
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const ExactState e = exact.At(r.t[i]);
    worst = std::max(worst, (r.y[i] - e.y).lpNorm<Eigen::Infinity>() / e.y.lpNorm<Eigen::Infinity>());
    if (r.t[i] > 0.0) {
      worst = std::max(worst, std::fabs(r.q[i](0) - e.q0) / std::fabs(e.q0));
      worst = std::max(worst, std::fabs(r.q[i](1) - e.q1) / std::fabs(e.q1));
    }
  }
  return worst;
}

struct Run {
  IntegrationResult result;
  Recorded out;
};

Run Integrate(LinearTestSystem& sys, IntegratorOptions o, double t1 = 4.0) {
  Run run;
  auto integrator = MakeIntegrator(o);
  run.result = integrator->Integrate(sys, 0.0, t1, ToStd(TestInitialState()), Recorder(run.out, 8, 2));
  return run;
}

const std::vector<std::string> kAllBackends = {"cvode-bdf", "cvode-bdf/klu", "cvode-bdf/spgmr",
                                               "cvode-adams", "dopri5", "euler", "rk4"};

// ---- Robertson's stiff chemical kinetics (non-linear, non-symmetric Jacobian) ------------------

class Robertson : public OdeSystem {
 public:
  bool provide_jacobian = true;
  long jac_calls = 0;
  int StateSize() const override { return 3; }
  bool Rhs(double, const double* y, double* f) override {
    f[0] = -0.04 * y[0] + 1e4 * y[1] * y[2];
    f[2] = 3e7 * y[1] * y[1];
    f[1] = -f[0] - f[2];
    return true;
  }
  bool HasJacobian() const override { return provide_jacobian; }
  // Column 2 has no diagonal entry on purpose.
  void JacobianPattern(std::vector<int>& colptr, std::vector<int>& rowind) const override {
    colptr = {0, 2, 5, 7};
    rowind = {0, 1, 0, 1, 2, 0, 1};
  }
  bool Jacobian(double, const double* y, double* v) override {
    ++jac_calls;
    v[0] = -0.04;
    v[1] = 0.04;
    v[2] = 1e4 * y[2];
    v[3] = -1e4 * y[2] - 6e7 * y[1];
    v[4] = 6e7 * y[1];
    v[5] = 1e4 * y[1];
    v[6] = -1e4 * y[1];
    return true;
  }
};

// Dense df/dy from the CSC values, and by central differences.
MatrixXd AnalyticJacobian(OdeSystem& sys, double t, const std::vector<double>& y) {
  const int n = sys.StateSize();
  std::vector<int> cp, ri;
  sys.JacobianPattern(cp, ri);
  std::vector<double> v(ri.size());
  BOOST_REQUIRE(sys.Jacobian(t, y.data(), v.data()));
  MatrixXd j = MatrixXd::Zero(n, n);
  for (int c = 0; c < n; ++c) {
    for (int k = cp[c]; k < cp[c + 1]; ++k) j(ri[k], c) += v[k];
  }
  return j;
}

MatrixXd FiniteDifferenceJacobian(OdeSystem& sys, double t, const std::vector<double>& y) {
  const int n = sys.StateSize();
  MatrixXd j(n, n);
  std::vector<double> yp = y, ym = y, fp(n), fm(n);
  for (int c = 0; c < n; ++c) {
    const double h = 1e-6 * std::max(1.0, std::fabs(y[c]));
    yp = y;
    ym = y;
    yp[c] += h;
    ym[c] -= h;
    sys.Rhs(t, yp.data(), fp.data());
    sys.Rhs(t, ym.data(), fm.data());
    for (int r = 0; r < n; ++r) j(r, c) = (fp[r] - fm[r]) / (2 * h);
  }
  return j;
}

}  // namespace

// ------------------------------------------------------------------------------------------------

BOOST_AUTO_TEST_CASE(names_and_status_strings) {
  const std::vector<std::string> expected = {"cvode-bdf", "cvode-adams", "dopri5", "euler", "rk4"};
  BOOST_TEST(concord::ode::IntegratorNames() == expected, boost::test_tools::per_element());
  for (const auto& name : expected) {
    IntegratorOptions o;
    o.name = name;
    BOOST_TEST(MakeIntegrator(o)->Name() == name);
  }
  BOOST_TEST(ToString(IntegratorStatus::kOk) == "ok");
  BOOST_TEST(ToString(IntegratorStatus::kTooMuchWork) == "too_much_work");
  BOOST_TEST(ToString(IntegratorStatus::kErrorTestFailures) == "error_test_failures");
  BOOST_TEST(ToString(IntegratorStatus::kConvergenceFailures) == "convergence_failures");
  BOOST_TEST(ToString(IntegratorStatus::kNonFinite) == "non_finite");
  BOOST_TEST(ToString(IntegratorStatus::kFailed) == "failed");
}

BOOST_AUTO_TEST_CASE(make_integrator_rejects_bad_options) {
  auto rejects = [](IntegratorOptions o, const std::string& word) {
    try {
      MakeIntegrator(o);
    } catch (const concord::InputError& e) {
      BOOST_TEST_INFO("message: " << e.what());
      BOOST_TEST(std::string(e.what()).find(word) != std::string::npos);
      BOOST_TEST(e.field() == "integrator." + word);
      return;
    }
    BOOST_ERROR("no InputError for " << word);
  };
  for (double bad : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN()}) {
    IntegratorOptions o;
    o.rtol = bad;
    rejects(o, "rtol");
    o = {};
    o.atol = bad;
    rejects(o, "atol");
    o = {};
    o.name = "rk4";
    o.step = bad;
    rejects(o, "step");
    o = {};
    o.output_dt = bad;
    rejects(o, "output_dt");
  }
  IntegratorOptions o;
  // An unknown name is an input error that lists the registered names; it never runs another.
  o.name = "cvode";
  try {
    MakeIntegrator(o);
    BOOST_ERROR("no InputError for an unknown integrator name");
  } catch (const concord::InputError& e) {
    BOOST_TEST_INFO("message: " << e.what());
    BOOST_TEST(std::string(e.what()).find("integrator.name") != std::string::npos);
    BOOST_TEST(std::string(e.what()).find("cvode-bdf, cvode-adams, dopri5, euler, rk4") != std::string::npos);
  }
  o = {};
  o.name = "cvode-bdf";
  o.linear_solver = "lapack";
  rejects(o, "linear_solver");
  o = {};
  o.max_step = -1.0;
  rejects(o, "max_step");
  o = {};
  o.max_steps = 0;
  rejects(o, "max_steps");
}

BOOST_AUTO_TEST_CASE(exact_solution_is_self_consistent) {
  // The reference itself: q1 = int |y1| needs y1 > 0 on the window, and the Van Loan quadrature
  // must match a fine composite Simpson rule on the exact trajectory.
  ExactSolution exact({0.0, 4.0}, {});
  const int m = 4000;
  double simpson0 = 0.0, simpson1 = 0.0;
  for (int i = 0; i <= m; ++i) {
    const ExactState e = exact.At(4.0 * i / m);
    BOOST_REQUIRE(e.y(1) > 0.0);
    const double w = (i == 0 || i == m) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    simpson0 += w * e.y(0) * e.y(0);
    simpson1 += w * e.y(1);
  }
  simpson0 *= 4.0 / m / 3.0;
  simpson1 *= 4.0 / m / 3.0;
  const ExactState end = exact.At(4.0);
  BOOST_TEST(end.q0 == simpson0, boost::test_tools::tolerance(1e-10));
  BOOST_TEST(end.q1 == simpson1, boost::test_tools::tolerance(1e-10));
}

BOOST_DATA_TEST_CASE(accuracy_against_matrix_exponential,
                     bdata::make(std::vector<std::string>{"cvode-bdf", "cvode-bdf/klu",
                                                          "cvode-bdf/spgmr", "cvode-adams",
                                                          "dopri5", "rk4"}) ^
                         bdata::make(std::vector<double>{1e-8, 1e-8, 1e-8, 1e-8, 1e-7, 1e-9}),
                     spec, bound) {
  LinearTestSystem sys;
  IntegratorOptions o = OptionsFor(spec);
  o.rtol = 1e-10;
  o.atol = 1e-12;
  o.step = 1e-3;
  o.output_dt = 0.0937;  // off the step grid: exercises each method's dense output
  const Run run = Integrate(sys, o);
  BOOST_TEST_REQUIRE(run.result.ok(), run.result.message);
  BOOST_TEST(run.out.t.size() == 44u);
  const double err = MaxRelativeError(run.out, ExactSolution({0.0, 4.0}, {}));
  BOOST_TEST_MESSAGE(spec << ": max relative error " << err << ", steps " << run.result.stats.steps
                          << ", f evals " << run.result.stats.rhs_evals);
  BOOST_TEST(err < bound);
}

BOOST_AUTO_TEST_CASE(euler_is_first_order) {
  std::vector<double> errors;
  for (double h : {4e-3, 2e-3, 1e-3}) {
    LinearTestSystem sys;
    IntegratorOptions o = OptionsFor("euler");
    o.step = h;
    o.output_dt = 0.1;
    const Run run = Integrate(sys, o);
    BOOST_TEST_REQUIRE(run.result.ok(), run.result.message);
    BOOST_TEST(run.result.stats.steps == std::lround(4.0 / h));
    errors.push_back(MaxRelativeError(run.out, ExactSolution({0.0, 4.0}, {})));
  }
  for (int i = 0; i + 1 < 3; ++i) {
    const double order = std::log2(errors[i] / errors[i + 1]);
    BOOST_TEST_MESSAGE("euler observed order " << order << " (errors " << errors[i] << " -> "
                                               << errors[i + 1] << ")");
    BOOST_TEST(std::fabs(order - 1.0) < 0.1);
  }
}

BOOST_AUTO_TEST_CASE(jacobians_match_finite_differences) {
  LinearTestSystem lin;
  lin.BeginSegment(0.0, 1.0);
  const std::vector<double> y = {0.3, -1.2, 0.7, 2.0, -0.4, 0.1, 1.5, -0.8};
  const MatrixXd a = AnalyticJacobian(lin, 0.5, y);
  const MatrixXd fd = FiniteDifferenceJacobian(lin, 0.5, y);
  BOOST_TEST((a - fd).lpNorm<Eigen::Infinity>() < 1e-7 * a.lpNorm<Eigen::Infinity>());

  Robertson rob;
  const std::vector<double> yr = {0.8, 2e-5, 0.2};
  const MatrixXd ar = AnalyticJacobian(rob, 1.0, yr);
  const MatrixXd fdr = FiniteDifferenceJacobian(rob, 1.0, yr);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      BOOST_TEST_INFO("entry " << i << "," << j);
      BOOST_TEST(std::fabs(ar(i, j) - fdr(i, j)) <= 1e-6 * std::max(1.0, std::fabs(ar(i, j))));
    }
  }
}

BOOST_AUTO_TEST_CASE(linear_solvers_agree_with_dense) {
  std::map<std::string, Run> runs;
  for (const std::string ls : {"dense", "klu", "spgmr"}) {
    LinearTestSystem sys;
    IntegratorOptions o = OptionsFor("cvode-bdf/" + ls);
    o.rtol = 1e-10;
    o.atol = 1e-12;
    o.output_dt = 0.25;
    runs[ls] = Integrate(sys, o);
    BOOST_TEST_REQUIRE(runs[ls].result.ok(), runs[ls].result.message);
    const auto& st = runs[ls].result.stats;
    BOOST_TEST_INFO(ls);
    BOOST_TEST(st.jac_evals == sys.jac_calls);
    if (ls == "spgmr") {
      BOOST_TEST(st.jac_evals == 0);
    } else {
      BOOST_TEST(st.jac_evals > 0);  // the analytic Jacobian is used by dense and KLU
    }
  }
  for (const std::string ls : {"klu", "spgmr"}) {
    const Recorded& a = runs[ls].out;
    const Recorded& d = runs["dense"].out;
    BOOST_TEST_REQUIRE(a.t.size() == d.t.size());
    double worst = 0.0;
    for (std::size_t i = 0; i < a.t.size(); ++i) {
      worst = std::max(worst, (a.y[i] - d.y[i]).lpNorm<Eigen::Infinity>() /
                                  d.y[i].lpNorm<Eigen::Infinity>());
      worst = std::max(worst, (a.q[i] - d.q[i]).lpNorm<Eigen::Infinity>() /
                                  std::max(1e-3, d.q[i].lpNorm<Eigen::Infinity>()));
    }
    BOOST_TEST_MESSAGE(ls << " vs dense: " << worst);
    BOOST_TEST(worst < 1e-8);
  }
}

BOOST_AUTO_TEST_CASE(stiff_robertson_linear_solvers) {
  // Non-linear and stiff: a wrongly assembled sparse Jacobian (transposed, misplaced diagonal)
  // makes Newton fail here. Dense uses CVODES' difference quotients (no Jacobian offered).
  const std::vector<double> reference = {0.7158270687, 9.185534764e-06, 0.2841637457};
  std::map<std::string, std::vector<double>> finals;
  std::map<std::string, long> steps;
  for (const std::string ls : {"dense", "klu", "spgmr"}) {
    Robertson rob;
    rob.provide_jacobian = ls == "klu";
    IntegratorOptions o = OptionsFor("cvode-bdf/" + ls);
    o.rtol = 1e-8;
    o.atol = 1e-14;
    o.output_dt = 40.0;
    std::vector<double> last;
    auto integrator = MakeIntegrator(o);
    const auto r = integrator->Integrate(rob, 0.0, 40.0, {1.0, 0.0, 0.0},
                                         [&](double, const double* y, const double*) {
                                           last.assign(y, y + 3);
                                         });
    BOOST_TEST_INFO(ls);
    BOOST_TEST_REQUIRE(r.ok(), r.message);
    if (rob.provide_jacobian) {
      BOOST_TEST(r.stats.jac_evals == rob.jac_calls);
    } else {
      BOOST_TEST(rob.jac_calls == 0);
    }
    BOOST_TEST_MESSAGE(ls << ": steps " << r.stats.steps << ", conv failures "
                          << r.stats.nonlinear_conv_failures << ", f evals " << r.stats.rhs_evals
                          << ", jac " << r.stats.jac_evals);
    finals[ls] = last;
    steps[ls] = r.stats.steps;
    for (int i = 0; i < 3; ++i) {
      BOOST_TEST(last[i] == reference[i], boost::test_tools::tolerance(1e-6));
    }
  }
  // KLU with the analytic Jacobian behaves like dense with difference quotients.
  BOOST_TEST(steps["klu"] < 1.3 * steps["dense"]);
  for (int i = 0; i < 3; ++i) {
    BOOST_TEST(finals["klu"][i] == finals["dense"][i], boost::test_tools::tolerance(1e-7));
  }
}

BOOST_AUTO_TEST_CASE(stiff_linear_analytic_jacobian_is_wired_correctly) {
  // Stiffness 1e5: Newton only converges with the right iteration matrix, so a mis-assembled
  // analytic Jacobian (dense scatter or KLU pattern) shows as failures and extra steps against
  // CVODES' own difference-quotient Jacobian.
  std::map<std::string, IntegrationResult> res;
  for (const std::string ls : {"dq", "dense", "klu"}) {
    LinearTestSystem sys(1e5);
    sys.provide_jacobian = ls != "dq";
    IntegratorOptions o = OptionsFor(std::string("cvode-bdf/") + (ls == "dq" ? "dense" : ls));
    o.rtol = 1e-8;
    o.atol = 1e-10;
    o.output_dt = 1.0;
    res[ls] = Integrate(sys, o).result;
    BOOST_TEST_INFO(ls);
    BOOST_TEST_REQUIRE(res[ls].ok(), res[ls].message);
    BOOST_TEST_MESSAGE("stiff " << ls << ": steps " << res[ls].stats.steps << ", conv failures "
                                << res[ls].stats.nonlinear_conv_failures << ", setups "
                                << res[ls].stats.linear_setups << ", f " << res[ls].stats.rhs_evals);
  }
  for (const std::string ls : {"dense", "klu"}) {
    BOOST_TEST_INFO(ls);
    BOOST_TEST(res[ls].stats.nonlinear_conv_failures <= res["dq"].stats.nonlinear_conv_failures + 2);
    BOOST_TEST(res[ls].stats.steps < 1.05 * res["dq"].stats.steps);
    BOOST_TEST(res[ls].stats.linear_setups < 1.05 * res["dq"].stats.linear_setups);
  }
}

BOOST_AUTO_TEST_CASE(klu_without_jacobian_throws_before_doing_anything) {
  LinearTestSystem sys;
  sys.provide_jacobian = false;
  long outputs = 0;
  auto integrator = MakeIntegrator(OptionsFor("cvode-bdf/klu"));
  BOOST_CHECK_THROW(integrator->Integrate(sys, 0.0, 1.0, ToStd(TestInitialState()),
                                          [&](double, const double*, const double*) { ++outputs; }),
                    concord::InputError);
  BOOST_TEST(outputs == 0);
  BOOST_TEST(sys.segments.empty());
  BOOST_TEST(sys.rhs_calls == 0);
}

BOOST_AUTO_TEST_CASE(wrong_initial_state_size_throws) {
  LinearTestSystem sys;
  for (const auto& name : concord::ode::IntegratorNames()) {
    auto integrator = MakeIntegrator(OptionsFor(name));
    try {
      integrator->Integrate(sys, 0.0, 1.0, {1.0, 2.0}, [](double, const double*, const double*) {});
      BOOST_ERROR(name << ": no DimensionError");
    } catch (const concord::DimensionError& e) {
      BOOST_TEST(e.matrix() == "y0");
      BOOST_TEST(std::string(e.what()) == "ode::Driver::Run: y0 is 2 x 1, expected " +
                                              std::to_string(sys.StateSize()) + " x 1");
    }
  }
}

BOOST_DATA_TEST_CASE(breakpoints_piecewise_forcing_and_resets,
                     bdata::make(kAllBackends) ^
                         bdata::make(std::vector<double>{1e-8, 1e-8, 1e-8, 1e-8, 1e-7, 3e-2, 1e-9}),
                     spec, bound) {
  LinearTestSystem sys;
  sys.true_breakpoints = {0.5, 1.3, 2.0, 3.1};
  // Messy on purpose: unsorted, duplicated, at t0 and t1, outside, NaN.
  sys.reported_breakpoints = {2.0, 0.5,  1.3, 0.0, 4.0, -1.0, 7.0, 3.1, 2.0,
                              std::numeric_limits<double>::quiet_NaN(), 1.3 + 1e-15};
  sys.resets[2.0] = {3, 0.7};
  IntegratorOptions o = OptionsFor(spec);
  o.rtol = 1e-10;
  o.atol = 1e-12;
  o.step = 1e-3;
  o.output_dt = 0.25;  // 0.5 and 2.0 are output times, 1.3 and 3.1 are not
  const Run run = Integrate(sys, o);
  BOOST_TEST_REQUIRE(run.result.ok(), run.result.message);

  const std::vector<std::pair<double, double>> expected_segments = {
      {0.0, 0.5}, {0.5, 1.3}, {1.3, 2.0}, {2.0, 3.1}, {3.1, 4.0}};
  BOOST_TEST_REQUIRE(sys.segments.size() == expected_segments.size());
  for (std::size_t k = 0; k < expected_segments.size(); ++k) {
    BOOST_TEST(sys.segments[k].first == expected_segments[k].first);
    BOOST_TEST(sys.segments[k].second == expected_segments[k].second);
  }
  BOOST_TEST(run.result.stats.restarts == 4);
  BOOST_TEST(sys.breakpoint_calls == sys.true_breakpoints, boost::test_tools::per_element());
  BOOST_TEST(!sys.evaluated_outside_segment);
  // Stepped exactly onto every breakpoint.
  for (double b : sys.true_breakpoints) {
    BOOST_TEST_INFO("breakpoint " << b);
    BOOST_TEST(std::count(sys.step_times.begin(), sys.step_times.end(), b) == 1);
  }
  BOOST_TEST(std::is_sorted(sys.step_times.begin(), sys.step_times.end()));

  const ExactSolution exact({0.0, 0.5, 1.3, 2.0, 3.1, 4.0}, sys.resets);
  const double err = MaxRelativeError(run.out, exact);
  BOOST_TEST_MESSAGE(spec << ": piecewise max relative error " << err);
  BOOST_TEST(err < bound);

  // The output at t = 2.0 is the state before the reset; the reset shows right after it.
  const auto at2 = std::find(run.out.t.begin(), run.out.t.end(), 2.0) - run.out.t.begin();
  BOOST_TEST_REQUIRE(at2 < static_cast<long>(run.out.t.size()));
  const double before = exact.At(2.0).y(3);
  BOOST_TEST(std::fabs(before - 0.7) > 0.1);
  BOOST_TEST(std::fabs(run.out.y[at2](3) - before) < std::max(bound, 1e-9) * 10);
  BOOST_TEST(std::fabs(run.out.y[at2](3) - before) < std::fabs(run.out.y[at2](3) - 0.7));
}

BOOST_DATA_TEST_CASE(output_grid_times_are_exact, bdata::make(kAllBackends), spec) {
  struct Window {
    double t0, t1, dt;
  };
  for (const Window w : {Window{0.1, 1.05, 0.07}, Window{0.0, 0.3, 0.1}, Window{2.0, 2.7, 0.1},
                         Window{0.0, 1.0, 0.3}}) {
    LinearTestSystem sys;
    sys.true_breakpoints = {0.5};
    sys.reported_breakpoints = {0.5};
    IntegratorOptions o = OptionsFor(spec);
    o.output_dt = w.dt;
    Recorded rec;
    auto integrator = MakeIntegrator(o);
    const auto r = integrator->Integrate(sys, w.t0, w.t1, ToStd(TestInitialState()), Recorder(rec, 8, 2));
    BOOST_TEST_REQUIRE(r.ok(), r.message);
    std::vector<double> expected;
    for (long k = 0; w.t0 + k * w.dt < w.t1 - 1e-9 * w.dt; ++k) expected.push_back(w.t0 + k * w.dt);
    expected.push_back(w.t1);
    BOOST_TEST_INFO("window [" << w.t0 << ", " << w.t1 << "] dt " << w.dt);
    BOOST_TEST(rec.t == expected, boost::test_tools::per_element());
    BOOST_TEST(rec.t.back() == w.t1);
    BOOST_TEST(r.t_reached == w.t1);
    const bool increasing =
        std::adjacent_find(rec.t.begin(), rec.t.end(), std::greater_equal<double>()) == rec.t.end();
    BOOST_TEST(increasing);
    // The first output is the initial state, the quadratures start at zero.
    BOOST_TEST((rec.y.front() - TestInitialState()).norm() == 0.0);
    BOOST_TEST(rec.q.front().norm() == 0.0);
  }
}

BOOST_AUTO_TEST_CASE(zero_length_window_outputs_the_initial_state) {
  for (const auto& name : concord::ode::IntegratorNames()) {
    LinearTestSystem sys;
    Recorded rec;
    auto integrator = MakeIntegrator(OptionsFor(name));
    const auto r = integrator->Integrate(sys, 1.0, 1.0, ToStd(TestInitialState()), Recorder(rec, 8, 2));
    BOOST_TEST(r.ok());
    BOOST_TEST(rec.t == std::vector<double>{1.0}, boost::test_tools::per_element());
  }
}

BOOST_DATA_TEST_CASE(rhs_failure_gives_non_finite,
                     bdata::make(kAllBackends) * bdata::make(std::vector<int>{0, 1, 2}), spec,
                     mode) {
  LinearTestSystem sys;
  sys.fail_after = 1.0;
  sys.fail_mode = mode;
  IntegratorOptions o = OptionsFor(spec);
  o.output_dt = 0.1;
  o.step = 1e-3;
  Run run;
  BOOST_CHECK_NO_THROW(run = Integrate(sys, o, 3.0));
  const auto& r = run.result;
  BOOST_TEST(ToString(r.status) == ToString(IntegratorStatus::kNonFinite));
  BOOST_TEST(!r.ok());
  BOOST_TEST(!r.message.empty());
  BOOST_TEST_MESSAGE(spec << ": " << r.message << " | t_reached " << r.t_reached);
  // Fixed steps stop at the last step end before the failure; adaptive ones close in on it.
  // Euler's state at 1.001 only uses f(1), so it gets one step past the failure time.
  const bool fixed = o.name == "euler" || o.name == "rk4";
  BOOST_TEST(r.t_reached <= (o.name == "euler" ? 1.0 + 1.0001e-3 : 1.0));
  BOOST_TEST(r.t_reached >= 1.0 - (fixed ? 1.0001e-3 : 1e-6));
  // Outputs already emitted stay emitted, and none lies past t_reached.
  std::size_t expected = 0;
  while (expected * 0.1 <= r.t_reached) ++expected;
  BOOST_TEST(run.out.t.size() == expected);
  BOOST_TEST(run.out.t.back() <= r.t_reached);
}

BOOST_DATA_TEST_CASE(max_steps_gives_too_much_work, bdata::make(kAllBackends), spec) {
  LinearTestSystem sys;
  IntegratorOptions o = OptionsFor(spec);
  o.max_steps = 25;
  Run run;
  BOOST_CHECK_NO_THROW(run = Integrate(sys, o));
  BOOST_TEST(ToString(run.result.status) == ToString(IntegratorStatus::kTooMuchWork));
  BOOST_TEST(run.result.stats.steps == 25);
  BOOST_TEST(run.result.t_reached < 4.0);
  BOOST_TEST(run.result.t_reached > 0.0);
  BOOST_TEST(!run.result.message.empty());
}

BOOST_DATA_TEST_CASE(error_decreases_with_tolerance,
                     bdata::make(std::vector<std::string>{"cvode-bdf", "dopri5", "cvode-adams"}),
                     spec) {
  std::vector<double> errors;
  for (double rtol : {1e-4, 1e-6, 1e-8}) {
    LinearTestSystem sys;
    IntegratorOptions o = OptionsFor(spec);
    o.rtol = rtol;
    o.atol = 1e-2 * rtol;
    o.output_dt = 0.0937;
    const Run run = Integrate(sys, o);
    BOOST_TEST_REQUIRE(run.result.ok(), run.result.message);
    errors.push_back(MaxRelativeError(run.out, ExactSolution({0.0, 4.0}, {})));
  }
  BOOST_TEST_MESSAGE(spec << ": errors " << errors[0] << " " << errors[1] << " " << errors[2]);
  BOOST_TEST(errors[1] < errors[0] / 10);
  BOOST_TEST(errors[2] < errors[1] / 10);
  BOOST_TEST(errors[0] < 1e-2);
}

BOOST_DATA_TEST_CASE(statistics_are_consistent, bdata::make(kAllBackends), spec) {
  LinearTestSystem sys;
  for (int k = 1; k < 200; ++k) sys.true_breakpoints.push_back(0.02 * k);
  sys.reported_breakpoints = sys.true_breakpoints;
  IntegratorOptions o = OptionsFor(spec);
  o.rtol = 1e-9;
  o.atol = 1e-11;
  o.step = 1e-3;
  o.output_dt = 0.05;
  const Run run = Integrate(sys, o);
  BOOST_TEST_REQUIRE(run.result.ok(), run.result.message);
  const auto& st = run.result.stats;
  BOOST_TEST_MESSAGE(spec << ": steps " << st.steps << ", f " << st.rhs_evals << ", jac "
                          << st.jac_evals << ", setups " << st.linear_setups << ", etf "
                          << st.error_test_failures << ", ncf " << st.nonlinear_conv_failures
                          << ", wall " << st.wall_time_s << " s");
  // Counters add up over the 199 restarts: every step reported to OnStep, every f call counted.
  BOOST_TEST(st.steps == static_cast<long>(sys.step_times.size()));
  BOOST_TEST(st.rhs_evals == sys.rhs_calls);
  BOOST_TEST(st.jac_evals == sys.jac_calls);
  BOOST_TEST(st.restarts == 199);
  BOOST_TEST(st.wall_time_s > 0.0);
  BOOST_TEST(run.result.options.name == o.name);
  BOOST_TEST(run.result.options.rtol == o.rtol);
  BOOST_TEST(run.result.options.linear_solver == o.linear_solver);
  BOOST_TEST(run.result.message.empty());
  // SPGMR without a preconditioner has nothing to set up.
  if (o.name == "cvode-bdf" && o.linear_solver != "spgmr") BOOST_TEST(st.linear_setups > 0);
  if (o.name == "rk4") BOOST_TEST(st.steps == 4000);
  const double err = MaxRelativeError(run.out, ExactSolution([] {
                                        std::vector<double> e{0.0};
                                        for (int k = 1; k < 200; ++k) e.push_back(0.02 * k);
                                        e.push_back(4.0);
                                        return e;
                                      }(),
                                                             {}));
  BOOST_TEST_MESSAGE(spec << ": error with 199 breakpoints " << err);
  BOOST_TEST(err < (o.name == "euler" ? 3e-2 : 1e-6));
}

BOOST_DATA_TEST_CASE(max_step_is_honoured,
                     bdata::make(std::vector<std::string>{"cvode-bdf", "cvode-adams", "dopri5"}),
                     spec) {
  LinearTestSystem sys;
  IntegratorOptions o = OptionsFor(spec);
  o.rtol = 1e-5;
  o.atol = 1e-7;
  o.max_step = 0.02;
  const Run run = Integrate(sys, o);
  BOOST_TEST_REQUIRE(run.result.ok(), run.result.message);
  double prev = 0.0, longest = 0.0;
  for (double t : sys.step_times) {
    longest = std::max(longest, t - prev);
    prev = t;
  }
  BOOST_TEST_MESSAGE(spec << ": longest step " << longest);
  BOOST_TEST(longest <= 0.02 * (1 + 1e-9));
  BOOST_TEST(longest > 0.015);  // the limit binds (at this tolerance the steps would be longer)
}

namespace {
// y' = -y, q' = cos(40 t): the quadrature varies much faster than the state.
class FastQuadrature : public OdeSystem {
 public:
  int StateSize() const override { return 1; }
  int QuadratureSize() const override { return 1; }
  bool Rhs(double, const double* y, double* f) override {
    f[0] = -y[0];
    return true;
  }
  bool QuadratureRhs(double t, const double*, double* g) override {
    g[0] = std::cos(40.0 * t);
    return true;
  }
};
}  // namespace

BOOST_DATA_TEST_CASE(quadrature_error_control_is_applied,
                     bdata::make(std::vector<std::string>{"cvode-bdf", "cvode-adams"}), spec) {
  double err[2] = {0.0, 0.0};
  long steps[2] = {0, 0};
  for (int on = 0; on < 2; ++on) {
    FastQuadrature sys;
    IntegratorOptions o = OptionsFor(spec);
    o.rtol = 1e-6;
    o.atol = 1e-9;
    o.output_dt = 0.1;
    o.quadrature_error_control = on == 1;
    auto integrator = MakeIntegrator(o);
    const auto r = integrator->Integrate(sys, 0.0, 5.0, {1.0}, [&](double t, const double*, const double* q) {
      err[on] = std::max(err[on], std::fabs(q[0] - std::sin(40.0 * t) / 40.0));
    });
    BOOST_TEST_REQUIRE(r.ok(), r.message);
    steps[on] = r.stats.steps;
  }
  BOOST_TEST_MESSAGE(spec << ": quadrature error off " << err[0] << " (" << steps[0]
                          << " steps), on " << err[1] << " (" << steps[1] << " steps)");
  BOOST_TEST(err[1] < 1e-5);
  BOOST_TEST(err[1] < err[0] / 100);
  BOOST_TEST(steps[1] > steps[0]);
}
