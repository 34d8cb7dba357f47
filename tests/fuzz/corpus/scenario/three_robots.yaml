# An example beyond the paper: three followers of different masses, robot 3 hearing robots 1 and
# 2 (weights 1 and 0.5), a permanent constant fault on robot 2 from t = 20 s, Lv's law.
# Gains: three_robots_gains.yaml, written by
#   concord synth data/scenarios/three_robots.yaml --objective min-trace --qmin 1
name: three_robots
horizon: 60
leader: {mass: 0.5, u: [1, 0]}
robots:
  1: {mass: 1.0}
  2: {mass: 3.0}
  3: {mass: 0.8}
topology:
  pinning: {1: 1}
  edges: [[2, 1], [3, 1], [3, 2, 0.5]]
gains: three_robots_gains.yaml
law: {name: lv, phi: 0.5}
faults:
  signals:
    - {robot: 2, component: vx, window: [20, .inf], constant: 0.3}
