horizon: 20
leader: {mass: 0.1, u: [1, 0], x0: [0, 0, 0, 0]}
agents: {generator: double_integrator, n: 6, seed: 3, mass: {distribution: loguniform, min: 0.2, max: 10}}
robots: {3: {mass: 4, offset: [-70, 0, 0, 0]}}
topology: {generator: knearest, k: 2, seed: 1, weights: {distribution: uniform, min: 0.5, max: 2}}
gains: {synthesise: {form: proof, objective: min-trace, qmin: 1, backend: care}}
law: {name: proposed, r: 5, phi: {all: 1, 3: 0.5}, beta0: 1}
faults:
  placement:
    - {count: 2, seed: 1, type: constant, window: [3, 5]}
    - {robots: [4, 5], type: ramp, window: [4, 8], magnitude: 1.5, slope: 0.2}
    - {robots: [2], type: noisy, window: [4, 8]}
integrator: {name: rk4, step: 0.01}
output: {dt: 0.1, robots: "1-3, 5", decimate: 2, format: csv}
