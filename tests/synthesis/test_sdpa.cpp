// The sdpa backend (issue 12): the request as one SDP solved by SDPA 7, checked against Ipopt on
// the paper's robots, against closed forms, on an infeasible request, and through its exported
// file solved by CVXOPT.
#define BOOST_TEST_MODULE sdpa
#include <boost/test/unit_test.hpp>
#include <boost/test/data/test_case.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include <unistd.h>

#include "lib/model/agent.h"
#include "solvers/common/errors.h"
#include "solvers/linalg/certificates.h"
#include "solvers/sdp/sdp.h"
#include "synthesis/formulations/sdp.h"
#include "synthesis/synthesis.h"
#include "tests/common/synth_request.h"

using namespace concord;
using namespace concord::synthesis;
namespace bdata = boost::unit_test::data;

namespace {

using concord_test::Opt;
using concord_test::Rel;

const std::vector<double> kPaperMasses = {0.2, 10.0, 2.0, 0.5, 0.5};
const std::vector<std::string> kCases = {"feasible", "max-qmin", "max-qmin/normalised", "max-rate", "min-trace",
                                         "min-cond"};

// As tests/synthesis/test_synthesis.cpp's PaperCase: form (8) at half its supremum 2 / (1 + m²).
SynthOptions PaperCase(const std::string& backend, const std::string& form, const std::string& c, double m) {
  SynthOptions o = Opt(backend, form, c.substr(0, c.find('/')), form == "form8" ? 0.5 * 2.0 / (1.0 + m * m) : 1.0);
  o.normalise = c.find("/normalised") != std::string::npos;
  return o;
}

Eigen::MatrixXd M1(double v) { return Eigen::MatrixXd::Constant(1, 1, v); }

}  // namespace

BOOST_AUTO_TEST_CASE(sdpa_is_built_in_and_registered) {
  BOOST_REQUIRE(sdp::SdpaAvailable());
  const SynthBackend& b = SynthBackends().Get("sdpa");
  BOOST_TEST((b.kind == BackendKind::kSemidefinite));
  BOOST_TEST(b.unavailable().empty());
  BOOST_TEST(!Supports("sdpa", Form::kProof, Objective::kMinCond));
  BOOST_TEST(Supports("sdpa", Form::kForm8, Objective::kMinCond));
}

// Every objective of both forms on the paper's five robots: the same status as Ipopt and, where
// both claim an optimum, the same certified objective to 1e-6 relative. "optimal" from sdpa means
// SDPA's phase pdOPT within its stated tolerances and a passed certificate.
BOOST_DATA_TEST_CASE(sdpa_and_ipopt_agree_on_the_paper_robots,
                     bdata::make(std::vector<std::string>{"form8", "proof"}) * bdata::make(kCases), form, c) {
  for (std::size_t k = 0; k < kPaperMasses.size(); ++k) {
    const double m = kPaperMasses[k];
    const Agent ag = DoubleIntegratorAgent(static_cast<int>(k) + 1, m);
    const SynthOptions so = PaperCase("sdpa", form, c, m);
    if (!Supports("sdpa", so.form, so.objective)) {
      BOOST_CHECK_THROW(SynthesizeAgent(ag.id, ag.A, ag.B, so), InputError);
      continue;
    }
    const AgentResult ref = SynthesizeAgent(ag.id, ag.A, ag.B, PaperCase("ipopt", form, c, m));
    const AgentResult r = SynthesizeAgent(ag.id, ag.A, ag.B, so);
    BOOST_TEST_INFO(form << " " << c << " m = " << m << ": sdpa " << r.status << " " << std::setprecision(12)
                         << r.objective << " vs ipopt " << ref.status << " " << ref.objective << "; " << r.message
                         << " " << r.evidence);
    BOOST_TEST(r.status == ref.status);
    if (r.status == Status::kUnbounded) continue;  // analytic (the proof form's plain max-qmin, max-rate)
    BOOST_TEST(r.certificate.passed, r.certificate.reason);
    BOOST_REQUIRE(r.sdp.has_value());
    BOOST_TEST((r.sdp->phase == "pdOPT" || r.sdp->phase == "pdFEAS"), r.sdp->phase);
    BOOST_TEST(r.sdp->gap <= r.sdp->gap_tolerance);
    BOOST_TEST(r.sdp->primal_error <= r.sdp->error_tolerance);
    BOOST_TEST(r.sdp->dual_error <= r.sdp->error_tolerance);
    if (r.status == Status::kOptimal) BOOST_TEST(Rel(r.objective, ref.objective) < 1e-6);
  }
}

// Closed forms, derived by hand (margins ε included, as the SDP poses them).
BOOST_AUTO_TEST_CASE(closed_form_scalar_cases) {
  const double eps = 1e-6;
  // Form (8), n = 1, a = −1, b = 1, Q = 6: 2aP − 2b² <= −Q − ε, so P >= (Q + ε − 2b²) / (−2a) = 2 + ε/2.
  const AgentResult t = SynthesizeAgent(1, M1(-1.0), M1(1.0), Opt("sdpa", "form8", "min-trace", 6.0));
  BOOST_TEST((t.status == Status::kOptimal), t.message);
  BOOST_TEST(std::abs(t.objective - (2.0 + eps / 2)) < 1e-6 * 2.0, std::setprecision(12) << t.objective);
  // The proof form, a = 1, b = 1, Q = 4: 2aP − 2b²P² <= −Q − ε has the least root
  // P = (a + sqrt(a² + 2b²(Q + ε))) / (2b²), i.e. 2 + O(ε).
  const AgentResult p = SynthesizeAgent(1, M1(1.0), M1(1.0), Opt("sdpa", "proof", "min-trace", 4.0));
  BOOST_TEST((p.status == Status::kOptimal), p.message);
  const double root = (1.0 + std::sqrt(1.0 + 2.0 * (4.0 + eps))) / 2.0;
  BOOST_TEST(std::abs(p.objective - root) < 1e-6 * root, std::setprecision(12) << p.objective << " vs " << root);
  // Form (8) normalised max-qmin, a = −1, b = 1: q = 2b² − 2aP with P <= 1 is largest at P = 1: 4.
  SynthOptions o = Opt("sdpa", "form8", "max-qmin");
  o.normalise = true;
  const AgentResult q = SynthesizeAgent(1, M1(-1.0), M1(1.0), o);
  BOOST_TEST((q.status == Status::kOptimal), q.message);
  BOOST_TEST(std::abs(q.objective - 4.0) < 1e-6, std::setprecision(12) << q.objective);
}

// The 2 × 2 block: one axis of the damped double integrator, A = [0 1; 0 −1/m], B = [0; 1/m]. The
// supremum of λ_min(Q) over every P of form (8) is the null-space bound 2 / (1 + m²), attained
// (docs/theorem1.md, "(8)"); the SDP's max-qmin reaches it less the margin ε.
BOOST_AUTO_TEST_CASE(closed_form_two_by_two_form8_supremum) {
  for (double m : {0.2, 0.5, 2.0, 10.0}) {
    Eigen::MatrixXd A(2, 2), B(2, 1);
    A << 0, 1, 0, -1 / m;
    B << 0, 1 / m;
    const AgentResult r = SynthesizeAgent(1, A, B, Opt("sdpa", "form8", "max-qmin"));
    BOOST_TEST_INFO("m = " << m << ": " << r.message);
    BOOST_TEST((r.status == Status::kOptimal));
    const double sup = 2.0 / (1.0 + m * m);
    BOOST_TEST(r.objective <= sup * (1 + 1e-12));
    BOOST_TEST(Rel(r.objective, sup) < 2e-6, std::setprecision(12) << r.objective << " vs " << sup);
  }
}

// Form (8) with λ_min(Q) above 2 / (1 + m²) has no P. SDPA's verdict on the request's own SDP is
// heuristic (pUNBD, or pdINF); the backend then solves max-qmin, whose optimum below the request
// is the proof, and whose dual Y (for the variable q: tr Y_condition = 1) is kept: Y ⪰ 0,
// ⟨F_k, Y⟩ = c_k for every variable, checked here in floating point.
BOOST_AUTO_TEST_CASE(an_infeasible_request_is_infeasible_with_the_dual_kept) {
  const double m = 2.0;
  const Agent ag = DoubleIntegratorAgent(1, m);
  const SynthOptions o = Opt("sdpa", "form8", "feasible", 1.1 * 2.0 / (1.0 + m * m));
  const AgentResult r = SynthesizeAgent(1, ag.A, ag.B, o);
  BOOST_TEST((r.status == Status::kInfeasible), r.message);
  BOOST_REQUIRE(r.sdp.has_value());
  BOOST_TEST((r.sdp->phase == "pdOPT" || r.sdp->phase == "pdFEAS"), r.sdp->phase);  // max-qmin's
  BOOST_TEST(r.evidence.find("null space") != std::string::npos, r.evidence);
  SynthOptions sup = o;
  sup.objective = Objective::kMaxQmin;
  const PosedSdp f = PoseSdp(ag.A, ag.B, o.qmin * Eigen::MatrixXd::Identity(4, 4), sup);
  BOOST_REQUIRE(r.sdp->dual.size() == f.sdp.problem.blocks.size());
  // ⟨F_k, Y⟩ per k, the upper-triangle entries counted twice off the diagonal.
  std::vector<double> inner(f.sdp.problem.m() + 1, 0.0);
  for (const auto& e : f.sdp.problem.entries) {
    const Eigen::MatrixXd& Y = r.sdp->dual[e.block];
    const double y = Y.cols() == 1 ? (e.i == e.j ? Y(e.i, 0) : 0.0) : Y(e.i, e.j);
    inner[e.k] += (e.i == e.j ? 1.0 : 2.0) * e.value * y;
  }
  for (const Eigen::MatrixXd& Y : r.sdp->dual) {
    if (Y.cols() == 1) BOOST_TEST(Y.minCoeff() >= -1e-9 * std::max(1.0, Y.cwiseAbs().maxCoeff()));
    else BOOST_TEST(linalg::MinEigSym(Y) >= -1e-9 * std::max(1.0, Y.norm()));
  }
  for (int k = 1; k <= f.sdp.problem.m(); ++k)
    BOOST_TEST(std::abs(inner[k] - f.sdp.problem.c(k - 1)) <= 1e-6, "k = " << k << ": " << inner[k]);
  // The dual objective ⟨F_0, Y⟩ bounds max-qmin: −⟨F_0, Y⟩ >= q for every feasible (P, q), and
  // it is below the request.
  BOOST_TEST(-inner[0] < o.qmin, -inner[0] << " vs " << o.qmin);
  BOOST_TEST(-inner[0] <= 2.0 / (1.0 + m * m) * (1 + 1e-6));
}

// The exported file, read back by CVXOPT (bench/peers/cvxopt_lmi.py), has the optimum SDPA finds.
BOOST_AUTO_TEST_CASE(the_exported_file_solved_by_cvxopt_gives_the_same_optimum) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("concord-test-sdpa-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const Agent ag = DoubleIntegratorAgent(1, 0.5);
  for (const auto& [form, objective] : std::vector<std::pair<std::string, std::string>>{
           {"form8", "min-trace"}, {"form8", "max-rate"}, {"proof", "min-trace"}}) {
    const SynthOptions o = PaperCase("sdpa", form, objective, 0.5);
    const SdpFormulation f = BuildSdp(ag.A, ag.B, o.qmin * Eigen::MatrixXd::Identity(4, 4), o);
    const sdp::Result s = sdp::SolveSdpa(f.problem);
    BOOST_REQUIRE((s.phase == sdp::Phase::kOptimal || s.phase == sdp::Phase::kPrimalDualFeasible));
    const std::filesystem::path file = dir / (form + "_" + objective + ".dat-s");
    {
      std::ofstream out(file);
      sdp::WriteSdpaSparse(f.problem, out, form + " " + objective);
    }
    const std::string cmd = "/usr/bin/python3 " CONCORD_SOURCE_DIR "/bench/peers/cvxopt_lmi.py " + file.string();
    FILE* pipe = ::popen(cmd.c_str(), "r");
    BOOST_REQUIRE(pipe);
    char line[1024] = {0};
    const bool read = std::fgets(line, sizeof line, pipe) != nullptr;
    BOOST_TEST(::pclose(pipe) == 0);
    BOOST_REQUIRE(read);
    std::istringstream in(line);
    std::string name, status;
    double primal = NAN, dual = NAN;
    in >> name >> status >> primal >> dual;
    BOOST_TEST_INFO(form << " " << objective << ": " << line);
    BOOST_TEST(status == "optimal");
    BOOST_TEST(Rel(primal, s.primal_objective) < 1e-6, std::setprecision(12) << primal << " vs " << s.primal_objective);
  }
  std::filesystem::remove_all(dir);
}

// SDPA calls exit(0) when LAPACK fails inside it. This SDP (form (8) min-trace for m = 0.2 with a
// block P ⪯ 1e4 I, which the backend no longer poses) makes it do so from SDPA's default start
// (λ* = 100): the solve must come back (aborted, then the next λ*), and the process go on.
BOOST_AUTO_TEST_CASE(an_sdpa_that_calls_exit_is_an_aborted_attempt_not_the_end_of_the_process) {
  const Agent ag = DoubleIntegratorAgent(1, 0.2);
  const int n = 4;
  sdp::Problem p;
  p.blocks = {n, n, n};
  p.c = Eigen::VectorXd::Zero(n * (n + 1) / 2);
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  int k = 0;
  for (int j = 0; j < n; ++j)
    for (int i = j; i < n; ++i, ++k) {
      Eigen::MatrixXd E = Eigen::MatrixXd::Zero(n, n);
      E(i, j) = E(j, i) = 1.0;
      if (i == j) p.c(k) = 1.0;
      p.Add(k + 1, 0, E);
      p.Add(k + 1, 1, -E);
      p.Add(k + 1, 2, -(ag.A * E + E * ag.A.transpose()));
    }
  p.Add(0, 0, 1e-6 * I);
  p.Add(0, 1, -1e4 * I);
  p.Add(0, 2, -(2.0 * ag.B * ag.B.transpose() - (0.05 + 1e-6) * I));
  sdp::Options first;
  first.lambda_stars = {1e2};
  const sdp::Result once = sdp::SolveSdpa(p, first);
  BOOST_TEST(once.aborted);
  BOOST_TEST((once.phase == sdp::Phase::kNoInfo));
  const sdp::Result r = sdp::SolveSdpa(p);  // λ* = 1e2, then 1e4
  BOOST_TEST(!r.aborted);
  BOOST_TEST((r.phase == sdp::Phase::kOptimal || r.phase == sdp::Phase::kPrimalDualFeasible), sdp::ToString(r.phase));
}
