schema: concord.sweep_spec/1
base: scenario.yaml
laws: hu
set: {faults: {noise_sigma: 0, robot_scale: {2: 10}}, law: {r: 2}}
samples: {method: random, n: 3}
per_robot: files
axes:
  - {key: faults.scale, bounds: [0.5, 2]}
  - {key: law.phi.3, range: {from: 1, to: 2, n: 1}}
