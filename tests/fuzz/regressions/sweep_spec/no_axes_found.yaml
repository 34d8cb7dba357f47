# r x gamma_2 grid on the paper scenario (proposed law, printnd where is V-dot <= 0 along the run? 8 x 8 = 64 poi ,bstanout a minute on
# 2 cores with --jobs 2 (noise off, horizon 100 s).
name: r_gamma2
description: "Adaptation rate r (law.r) against gamma_2 of (9) (lyapunov.gamma2), proposed law, noise off"
base: ../paper/scenario.yaml
laws: [proposed]
gains: fixed
set:
  faults.noise_sigma: 0      # noise oum}
