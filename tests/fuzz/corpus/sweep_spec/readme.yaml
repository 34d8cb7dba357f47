name: r_gamma2
description: "r against gamma_2"
base: ../paper/scenario.yaml
laws: [proposed, lv]
gains: fixed
synthesis: {form: proof, objective: min-trace, qmin: 1, epsilon: 1e-6, backend: ipopt, gain_convention: paper}
set:
  faults.noise_sigma: 0
  horizon: 60
seed: 7
samples: {method: lhs, n: 20}
divergence_threshold: 1.0e8
analysis_dt: 0.1
per_robot: auto
axes:
  - {key: law.r, values: [1, 2, 5]}
  - {key: lyapunov.gamma2, range: {from: 0.1, to: 10, n: 8, scale: log}}
  - {key: robots.2.mass, bounds: [1, 20], scale: log}
  - {key: topology, values: [fig3, fig14, ring, "random:3"]}
heatmaps:
  - {x: law.r, y: lyapunov.gamma2, value: margin_min, boundary: margin_min, level: 0, law: proposed}
