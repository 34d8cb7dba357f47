// A parameter that is one scalar for every robot, with optional per-robot values.
#pragma once

#include <map>
#include <string>

namespace concord {

struct PerRobot {
  double all = 0.0;
  std::map<int, double> by_robot;
  PerRobot() = default;
  PerRobot(double v) : all(v) {}  // NOLINT: a scalar applies to every robot
  double at(int i) const {
    auto it = by_robot.find(i);
    return it == by_robot.end() ? all : it->second;
  }
};

// "1" or "1 (robot 3: 0.5)": for the readings written into outputs.
std::string ToString(const PerRobot& p);

}  // namespace concord
