// The expanded network of a scenario as bench/peers/scipy_network.py reads it (network.json):
// agents, CSR in-neighbours, pinning, gains and the proposed law's options, row-major.
#pragma once

#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "lib/scenario/scenario.h"

namespace concord::bench {

inline double LawValue(const nlohmann::json& law, const char* key, int i) {
  const nlohmann::json& v = law.at(key);
  if (v.is_number()) return v.get<double>();
  const std::string id = std::to_string(i);
  return v.contains(id) ? v.at(id).get<double>() : v.at("all").get<double>();
}

// The expanded network for the peer: agents, CSR in-neighbours, pinning, gains, law options.
inline void WriteNetworkJson(const Scenario& s, const std::string& path) {
  const Platoon p = BuildPlatoon(s);
  const int N = static_cast<int>(p.followers.size());
  auto flat = [](const Eigen::MatrixXd& M, nlohmann::json& out) {  // row-major
    for (Eigen::Index r = 0; r < M.rows(); ++r)
      for (Eigen::Index c = 0; c < M.cols(); ++c) out.push_back(M(r, c));
  };
  nlohmann::json d;
  d["horizon"] = s.horizon;
  d["output_dt"] = s.integrator.output_dt;
  d["atol"] = s.integrator.atol;
  d["n"] = p.leader.n();
  d["m"] = p.leader.m();
  nlohmann::json& L = d["leader"];
  L["A"] = nlohmann::json::array(), L["B"] = nlohmann::json::array();
  flat(p.leader.A, L["A"]);
  flat(p.leader.B, L["B"]);
  L["x0"] = std::vector<double>(p.leader.x0.data(), p.leader.x0.data() + p.leader.n());
  L["u"] = std::vector<double>(p.leader_u.data(), p.leader_u.data() + p.leader.m());
  nlohmann::json& F = d["followers"];
  F["count"] = N;
  F["vx_index"] = p.leader.vx_index;
  for (const char* k : {"A", "B", "x0", "offset"}) F[k] = nlohmann::json::array();
  nlohmann::json& G = d["graph"];
  G["rows"] = nlohmann::json::array({0}), G["cols"] = nlohmann::json::array(), G["weights"] = nlohmann::json::array(),
  G["pinning"] = nlohmann::json::array();
  nlohmann::json& K = d["gains"];
  for (const char* k : {"P", "K", "Gamma"}) K[k] = nlohmann::json::array();
  const nlohmann::json law = ToJson(s).at("law");
  nlohmann::json& W = d["law"];
  W["name"] = law.at("name");
  for (const char* k : {"r", "phi", "c0", "beta0"}) W[k] = nlohmann::json::array();
  for (int i = 1; i <= N; ++i) {
    const Agent& a = p.followers[i - 1];
    flat(a.A, F["A"]);
    flat(a.B, F["B"]);
    flat(a.x0.transpose(), F["x0"]);
    flat(a.offset.transpose(), F["offset"]);
    for (const auto& nb : p.graph.InNeighbours(i)) {
      G["cols"].push_back(nb.j - 1);
      G["weights"].push_back(nb.w);
    }
    G["rows"].push_back(G["cols"].size());
    G["pinning"].push_back(p.graph.g(i));
    const AgentGains& g = p.gains.robots.at(i);
    flat(g.P, K["P"]);
    flat(g.K, K["K"]);
    flat(g.Gamma, K["Gamma"]);
    for (const char* k : {"r", "phi", "c0", "beta0"}) W[k].push_back(LawValue(law, k, i));
  }
  std::ofstream(path) << d.dump();
}

}  // namespace concord::bench
