# Fault magnitude on robot 2 from 0.1x to 20x (log range; 10x is the paper's "high" severity),
# under the proposed law and the two laws it is compared with. 3 x 12 = 36 points.
name: fault_magnitude
description: "f_2 scaled 0.1x to 20x (faults.robot_scale.2), proposed, Hu's and Lv's laws, noise off"
base: ../paper/scenario.yaml
laws: [proposed, hu, lv]
gains: fixed
set:
  faults.noise_sigma: 0
axes:
  - key: faults.robot_scale.2
    range: {from: 0.1, to: 20, n: 12, scale: log}
