# The gains printed in Section IV of Mohd Subha et al. (IEEE Access 2021), exactly as printed.
# P_1..P_4 as printed (they are not symmetric; concord uses them as given and reports it);
# P_5 = P_4 and K_5 = K_4 as the paper states. K_1..K_4 and Gamma_1 as printed; the paper
# prints no Gamma_2..Gamma_5. By default (law.gains_from: P) K_i = -B_i^T P_i and
# Gamma_i = P_i B_i B_i^T P_i are computed from these P_i; law.gains_from: file needs K and
# Gamma for every robot, which this file does not have.
schema: concord.gains/1
source: "Mohd Subha et al., IEEE Access 9 (2021), Section IV"
convention: paper
robots:
  1:
    P: [[0.0406, 0, 0.0338, 0],
        [0, 0.0373, 0, 0.0677],
        [0.0338, 0, 0.4082, 0],
        [0, 0.0135, 0, 0.0731]]
    K: [[-0.1690, 0, -2.0410, 0],
        [0, -0.0677, 0, -0.3657]]
    Gamma: [[0.0286, 0, 0.3449, 0],
            [0, 0.0229, 0, 0.1238],
            [0.3449, 0, 4.1657, 0],
            [0, 0.0248, 0, 0.1337]]
  2:
    P: [[0.5521, 0, 1.3611, 0],
        [0, 0.8458, 0, 0.5756],
        [1.3611, 0, 11.5188, 0],
        [0, 5.7562, 0, 18.4969]]
    K: [[-0.1361, 0, -1.1519, 0],
        [0, -0.5756, 0, -1.8497]]
  3:
    P: [[0.6408, 0, 0.6366, 0],
        [0, 0.6451, 0, 0.4759],
        [0.6366, 0, 2.3685, 0],
        [0, 0.9519, 0, 3.1305]]
    K: [[-0.3183, 0, -1.1842, 0],
        [0, -0.4759, 0, -1.5653]]
  4: &robot4
    P: [[0.1939, 0, 0.1719, 0],
        [0, 0.1961, 0, 0.2282],
        [0.1719, 0, 0.9251, 0],
        [0, 0.1141, 0, 0.4414]]
    K: [[-0.3437, 0, -1.8501, 0],
        [0, -0.2282, 0, -0.8829]]
  5: *robot4
