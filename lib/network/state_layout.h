// Where each quantity sits in the closed loop's state y = [x_0, x_1, ..., x_N, z_1, ..., z_N]:
// n entries per robot (the leader is robot 0), then na adaptive states per follower. The one
// place that knows the layout; every reader of a trajectory asks it.
#pragma once

namespace concord {

struct SimulationResult;

class StateLayout {
 public:
  StateLayout(int n, int followers, int adaptive_per_robot)
      : n_(n), N_(followers), na_(adaptive_per_robot) {}

  int n() const { return n_; }
  int followers() const { return N_; }
  int adaptive_per_robot() const { return na_; }
  int size() const { return n_ * (N_ + 1) + na_ * N_; }

  // x_i starts here (i = 0: the leader); its j-th entry.
  int RobotOffset(int i) const { return n_ * i; }
  int Robot(int i, int j) const { return RobotOffset(i) + j; }
  int Leader(int j) const { return Robot(0, j); }
  // z_i (i = 1..N) starts here; its a-th adaptive state.
  int AdaptiveOffset(int i) const { return n_ * (N_ + 1) + na_ * (i - 1); }
  int Adaptive(int i, int a) const { return AdaptiveOffset(i) + a; }

 private:
  int n_, N_, na_;
};

// The layout of a run's trajectory (its n, followers and adaptive states per robot).
StateLayout StateLayoutOf(const SimulationResult& r);

}  // namespace concord
