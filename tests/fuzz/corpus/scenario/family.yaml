horizon: 20
leader: {mass: 0.1, u: [1, 0], x0: [0, 0, 0, 0]}
schema: concord.scenario/1
robots: {1: {mass: 0.2}, 2: {mass: 10}, 3: {mass: 2, x0: [0, 1, 0, 0]}}
topology: {edges: [[1, 0], [2, 1], [3, 2]], pinning: {1: 1}}
gains:
  family: {file: published_gains.yaml, draw: by-mass, masses: [0.2, 10, 2, 0.5, 0.5], perturb: {relative: 0.05, seed: 2}}
law: {name: lv, gains_from: P}
faults:
  enabled: true
  scale: 2
  robot_scale: {2: 10}
  signals:
    - {robot: 1, component: vx, window: [3, 5], constant: 2, noise: true, noise_sigma: 0.2, noise_mean: 0.1, stream: 7}
    - {robot: 3, component: 1, window: [3, .inf], ramp: [0.1, -3]}
isolation: {enabled: true, signal: u, threshold: {all: 50, 2: 20}, reading: stopped_broadcast, braking: coast, dwell: 0.5}
topology_edits:
  - {t: 10, add: [[3, 1]], remove: [[3, 2]]}
  - {t: 5, remove: [[2, 1]], add: [[2, 0]]}
integrator: {name: cvode-bdf, rtol: 1.0e-6, atol: 1.0e-8, max_steps: 100000, linear_solver: dense}
metrics: {band: 0.02}
lyapunov: {gamma1: {all: 1, 2: 2}, gamma2: 0.5}
