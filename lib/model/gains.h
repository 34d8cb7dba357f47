// Gain matrices of each follower: P_i, K_i, Gamma_i (and the Q_i they were designed for).
#pragma once

#include <map>
#include <string>

#include <Eigen/Dense>

#include "lib/model/agent.h"

namespace concord {

struct AgentGains {
  Eigen::MatrixXd P;
  Eigen::MatrixXd K;      // as used by the laws
  Eigen::MatrixXd Gamma;  // as used by the laws
  Eigen::MatrixXd K_file, Gamma_file, Q;  // as written in the file (may be empty)
};

struct GainSet {
  std::string source;                // file it came from
  std::string convention = "paper";  // paper: K = -B^T P, Gamma = P B B^T P; inverse: with P^{-1}
  std::map<int, AgentGains> robots;  // 1..N
};

// Reads a gains file (format of data/paper/published_gains.yaml). Throws InputError naming the
// file, the robot and the matrix.
GainSet LoadGains(const std::string& path);

// Fills K and Gamma of each robot: from P under the set's convention (from = "P"), or from the
// file's K and Gamma (from = "file"). P is used exactly as given, never symmetrised.
// Checks sizes against the agents; throws InputError.
void CompleteGains(GainSet& gains, const std::map<int, Agent>& agents, const std::string& from);

// The gains file text (format of data/paper/published_gains.yaml); header lines become comments.
// notes[i] (if present) is written as a comment above robot i.
std::string GainsToYaml(const GainSet& gains, const std::string& header,
                        const std::map<int, std::string>& notes = {});

Eigen::MatrixXd GainK(const Eigen::MatrixXd& P, const Eigen::MatrixXd& B, const std::string& convention);
Eigen::MatrixXd GainGamma(const Eigen::MatrixXd& P, const Eigen::MatrixXd& B,
                          const std::string& convention);

}  // namespace concord
