# The leakage phi of the c update (law.phi; the paper does not give it) from 0.01 to 100, crossed
# with the fault magnitude on robot 2 (1x and 10x). 2 x 10 = 20 points.
name: phi
description: "phi (law.phi) 0.01 to 100 against low and high severity, proposed law, noise off"
base: ../paper/scenario.yaml
laws: [proposed]
gains: fixed
set:
  faults.noise_sigma: 0
axes:
  - key: faults.robot_scale.2
    values: [1, 10]
  - key: law.phi
    range: {from: 0.01, to: 100, n: 10, scale: log}
heatmaps:
  - {x: law.phi, y: faults.robot_scale.2, value: ise_sum}
