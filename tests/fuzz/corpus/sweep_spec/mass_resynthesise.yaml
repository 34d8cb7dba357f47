# Robot 2's mass sampled (Latin hypercube, seeded) with the gains re-designed at every point by
# concord synth's Ipopt min-trace (proof form), since a swept mass changes what the gains should be.
name: mass_resynthesise
description: "robots.2.mass sampled in [1, 20] (lhs), gains re-synthesised per point, noise off"
base: ../paper/scenario.yaml
laws: [proposed]
seed: 7
gains: resynthesise
synthesis: {form: proof, objective: min-trace, qmin: 1, backend: ipopt}
set:
  faults.noise_sigma: 0
  horizon: 60
samples: {method: lhs, n: 8}
axes:
  - key: robots.2.mass
    bounds: [1, 20]
    scale: log
