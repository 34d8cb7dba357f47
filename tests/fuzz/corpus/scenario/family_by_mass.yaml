horizon: 10
leader: {mass: 0.1, u: [1, 0]}
agents: {generator: double_integrator, n: 8, seed: 3, mass: {distribution: loguniform, min: 0.2, max: 10}}
topology: {generator: knearest, k: 2}
gains:
  family: {file: published_gains.yaml, draw: by-mass, masses: [0.2, 10, 2, 0.5, 0.6], perturb: {relative: 0.05, seed: 2}}
law: {name: proposed}
faults: {enabled: false}
