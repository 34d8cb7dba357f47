# What the paper (Mohd Subha et al., IEEE Access 2021) leaves out, and why concord uses what it
# uses. `concord reproduce` reads each key's effective value from every run's resolved scenario
# and lists it beside the reason; nothing here is tuned toward the paper's numbers.
schema: concord.paper_assumptions/1
assumptions:
  - key: leader.x0
    what: the leader's initial state
    why: not printed; the leader starts at rest at the origin (Fig. 5 starts every robot at rest)
  - key: robots.*.x0
    what: the followers' initial states
    why: not printed; each follower starts at rest in formation, x_i(0) = d_i (20 m behind its predecessor, Section IV)
  - key: topology
    what: the communication graph of Fig. 3
    why: Fig. 3 is not printed in the text; the text implies the chain leader -> 1 -> 2 -> 3 -> 4 -> 5 (Fig. 14 adds 1 -> 3)
  - key: law.phi
    what: the leakage rate phi_i of the c_i update
    why: not given by the paper; 1
  - key: law.c0
    what: the initial adaptive gain c_i(0)
    why: 2 for the proposed law (Section IV); Lv's and Hu's laws give none, so 1
  - key: law.hu_feedforward
    what: the constant gain of Hu's feed-forward term
    why: the paper describes Hu's law [30] only in words (docs/laws.md); 1
  - key: law.sum_form
    what: the reading of the sums in the c_i and beta_i updates of (4)
    why: the analysis (13) uses eta_i; the printed sums are the `printed` reading
  - key: law.gains_from
    what: where K_i and Gamma_i come from
    why: K_i = -B_i^T P_i and Gamma_i = P_i B_i B_i^T P_i from the printed P_i (the printed K_i, Gamma_i match them to rounding)
  - key: faults.noise_sigma
    what: the standard deviation of the white noise omega in f_x4, f_y4
    why: not given by the paper; 0.1, held over each sample period T = 0.001 s
  - key: faults.seed
    what: the noise seed
    why: a fixed seed makes every run repeatable; the noise is a function of (seed, stream, sample)
  - key: lyapunov.gamma1
    what: gamma_i1 of the Lyapunov function (9)
    why: not given by the paper; 1
  - key: lyapunov.gamma2
    what: gamma_i2 of the Lyapunov function (9)
    why: not given by the paper; 1
  - key: metrics.band
    what: the velocity band of the convergence times the claims compare
    why: the paper compares convergence times without defining them; |v_xi - v_x0| <= 0.01 m/s for good
  - key: integrator.name
    what: the integrator
    why: the paper's T = 0.001 s is its simulation step; concord integrates the continuous-time model at rtol 1e-8 and stops at every discontinuity
  - key: isolation.enabled
    what: whether robots may withdraw (Table 3, Figs 13-15 only)
    why: on in the isolation runs only; Table 2's runs have no isolation
  - key: isolation.threshold
    what: the isolation threshold v-bar_xi on |v_xi|
    why: the paper gives none; 1.5 m/s, 50 % above the leader's cruising speed of 1 m/s
  - key: isolation.reading
    what: what withdrawing does to the graph
    why: "cut: every edge leaving the robot is removed (\"cutting off communication\", which Fig. 14's recovery needs)"
  - key: isolation.braking
    what: how a withdrawn robot stops
    why: "instant: its velocity is set to zero and it stays put (\"stops moving\", Fig. 13)"
  - key: isolation.dwell
    what: how long every follower must stay inside the band before isolation is armed ("after the first consensus convergence")
    why: not given by the paper; 1 s
  - key: faults.robot_scale
    what: the fault that triggers the isolation of robot 2
    why: "the paper does not say; the isolation runs use the high severity (10 x f_2), the fault magnitude its isolation discussion follows"
