# A generated platoon (docs/generated.md) whose size is one key:
#   concord simulate data/scenarios/platoon.yaml --set agents.n=10000 --out DIR --no-plots
# n followers with masses drawn uniformly in [0.2, 10], each hearing its three nearest
# predecessors (robots 1..3 hear the leader), the proposed law, gains designed when the scenario
# is loaded (proof form, min-trace, qmin 1), the paper's constant fault on two seeded robots, no
# noise. 20 robots by default, so that the tests and scripts/compare_outputs.sh stay fast.
name: platoon
description: "Generated platoon: n robots of random masses, k = 3 nearest predecessors, gains synthesised on load"
horizon: 100
leader: {mass: 0.1, u: [1, 0]}
agents:
  generator: double_integrator
  n: 20
  seed: 1
  mass: {distribution: uniform, min: 0.2, max: 10}
topology: {generator: knearest, k: 3}
gains:
  synthesise: {form: proof, objective: min-trace, qmin: 1, backend: care}
law: {name: proposed}
faults:
  noise_sigma: 0
  placement:
    - {count: 2, seed: 1, type: constant, window: [30, 50]}   # f_x = 2, f_y = -2 (the paper's a)
integrator: {name: dopri5, rtol: 1.0e-6, atol: 1.0e-8}
output: {dt: 0.1}
