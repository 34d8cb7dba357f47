# r x gamma_2 grid on the paper scenario (proposed law, printed gains): where does the bound (20)
# certify V-dot <= 0, and where is V-dot <= 0 along the run? 8 x 8 = 64 points, about a minute on
# 2 cores with --jobs 2 (noise off, horizon 100 s).
name: r_gamma2
description: "Adaptation rate r (law.r) against gamma_2 of (9) (lyapunov.gamma2), proposed law, noise off"
base: ../paper/scenario.yaml
laws: [proposed]
gains: fixed
set:
  faults.noise_sigma: 0      # noise off: no restart every 1 ms (README, "Sweeps")
axes:
  - key: law.r
    range: {from: 0.5, to: 50, n: 8, scale: log}
  - key: lyapunov.gamma2
    range: {from: 0.1, to: 10, n: 8, scale: log}
heatmaps:
  - {x: law.r, y: lyapunov.gamma2, value: margin_min, boundary: margin_min, level: 0}
  - {x: law.r, y: lyapunov.gamma2, value: vdot_nonpositive_fraction, boundary: vdot_nonpositive_fraction, level: 0.5}
  - {x: law.r, y: lyapunov.gamma2, value: ise_sum}
