# The paper's Section IV setup (Mohd Subha et al., IEEE Access 2021) with DESIGN.md's defaults
# where the paper is silent. Every key is documented in README.md ("Scenario format").
name: paper
description: "Heterogeneous platoon of Section IV: leader and five followers, Fig. 3 chain, low severity"
horizon: 100                 # s
leader:
  mass: 0.1                  # m_0 (Table 1)
  u: [1, 0]                  # constant input: v_x0 -> 1 m/s
  x0: [0, 0, 0, 0]           # at rest at the origin (not given by the paper)
robots:                      # Table 1 masses; each starts at rest in formation, d_i = [-20 i, 0, 0, 0]
  1: {mass: 0.2}
  2: {mass: 10}
  3: {mass: 2}
  4: {mass: 0.5}
  5: {mass: 0.5}
topology: fig3               # the chain leader -> 1 -> 2 -> 3 -> 4 -> 5 (Fig. 3 is not printed)
gains: published_gains.yaml  # relative to this file
law:
  name: proposed
  r: 5                       # Section IV
  phi: 1                     # not given by the paper
  # c0 (c_i(0)) is left to each law's default: proposed 2 (Section IV); lv and hu 1 (not given)
  beta0: 1                   # beta_i(0), Section IV
  sum_form: eta              # the analysis' eta_i in the c and beta updates (printed: the sums of (4))
  w_source: xi               # w_i = xi_i^T P_i xi_i as printed
  leakage: quadratic         # -phi (c_i - 1)^2 as printed
  gains_from: P              # K_i = -B_i^T P_i, Gamma_i = P_i B_i B_i^T P_i from the printed P_i
faults:
  enabled: true
  scale: 1                   # multiplies every signal, noise included
  robot_scale: {}            # robot_scale: {2: 10} is the paper's "high" severity
  noise_sigma: 0.1           # standard deviation of omega (not given by the paper)
  seed: 1
  sample_period: 0.001       # T: noise is held over each sample period
  signals:                   # Section IV with a = 2, b = 1.5, d = 1.5
    - {robot: 1, component: vx, window: [30, 50], constant: 2}        # f_x1 = a
    - {robot: 1, component: vy, window: [30, 50], constant: -2}       # f_y1 = -a
    - {robot: 2, component: vx, window: [30, 50], ramp: [0.1, -3]}    # f_x2 = 0.1 t - 2b
    - {robot: 2, component: vy, window: [30, 50], ramp: [-0.1, 3]}    # f_y2 = -0.1 t + 2b
    - {robot: 4, component: vx, window: [40, 80], constant: 1.5, noise: true}   # f_x4 = d + omega
    - {robot: 4, component: vy, window: [40, 80], constant: -1.5, noise: true}  # f_y4 = -d + omega
lyapunov:
  gamma1: 1                  # gamma_i1 of (9) (not given by the paper)
  gamma2: 1                  # gamma_i2 of (9) (not given by the paper)
integrator:
  name: dopri5               # fastest at every accuracy here (README, "Integrators")
  rtol: 1.0e-8
  atol: 1.0e-10
  step: 0.001                # fixed-step methods: the paper's T
output:
  dt: 0.01
metrics:
  band: 0.01                 # m/s, for convergence times
