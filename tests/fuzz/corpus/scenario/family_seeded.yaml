schema: concord.scenario/1
horizon: 5
leader: {mass: 0.1, u: [1, 0]}
agents: {generator: double_integrator, n: 12, seed: 1, mass: {distribution: uniform, min: 0.5, max: 5}}
topology: {generator: random, k: 2, seed: 4}
gains: {family: {file: three_robots_gains.yaml, draw: seeded, seed: 5, perturb: {relative: 0.2}}}
law: {name: hu, gains_from: P}
faults: {noise_sigma: 0, placement: [{count: 2, seed: 1, type: ramp, window: [1, 3]}]}
