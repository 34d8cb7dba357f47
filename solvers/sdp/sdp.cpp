#include "solvers/sdp/sdp.h"

#include <cstdio>

namespace concord::sdp {

namespace {

std::string Exact(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

}  // namespace

void Problem::Add(int k, int block, const Eigen::MatrixXd& F) {
  for (int j = 0; j < F.cols(); ++j)
    for (int i = 0; i <= j; ++i)
      if (F(i, j) != 0.0) entries.push_back({k, block, i, j, F(i, j)});
}

std::string ToString(Phase phase) {
  switch (phase) {
    case Phase::kNoInfo: return "noINFO";
    case Phase::kPrimalFeasible: return "pFEAS";
    case Phase::kDualFeasible: return "dFEAS";
    case Phase::kPrimalDualFeasible: return "pdFEAS";
    case Phase::kPrimalDualInfeasible: return "pdINF";
    case Phase::kPrimalFeasibleDualInfeasible: return "pFEAS_dINF";
    case Phase::kPrimalInfeasibleDualFeasible: return "pINF_dFEAS";
    case Phase::kOptimal: return "pdOPT";
    case Phase::kPrimalUnbounded: return "pUNBD";
    case Phase::kDualUnbounded: return "dUNBD";
  }
  return "noINFO";
}

bool LmiInfeasible(Phase phase) {
  return phase == Phase::kPrimalUnbounded || phase == Phase::kPrimalFeasibleDualInfeasible;
}

bool LmiUnbounded(Phase phase) {
  return phase == Phase::kDualUnbounded || phase == Phase::kPrimalInfeasibleDualFeasible;
}

void WriteSdpaSparse(const Problem& p, std::ostream& out, const std::string& comment) {
  out << '"' << comment << "\"\n" << p.m() << " = mDIM\n" << p.blocks.size() << " = nBLOCK\n";
  for (std::size_t b = 0; b < p.blocks.size(); ++b) out << (b ? " " : "") << p.blocks[b];
  out << " = bLOCKsTRUCT\n";
  for (int k = 0; k < p.m(); ++k) out << (k ? " " : "") << Exact(p.c(k));
  out << '\n';
  for (const Entry& e : p.entries)
    out << e.k << ' ' << e.block + 1 << ' ' << e.i + 1 << ' ' << e.j + 1 << ' ' << Exact(e.value) << '\n';
}

}  // namespace concord::sdp
