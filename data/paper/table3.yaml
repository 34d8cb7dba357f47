# Table 3 of Mohd Subha et al. (IEEE Access 2021): the proposed law's ISE and IAE of
# v_xi - v_x0 before and after robot 2 is isolated, in the Fig. 3 chain and in Fig. 14.
# n/a (the isolated robot) is written as null.
schema: concord.paper_table/1
source: "Table 3, Proposed adaptive law performance indices before and after isolation"
indices: [ise, iae]
law: proposed
cases:
  before_isolation: {1: [0.008551, 0.2347], 2: [3.932, 12.82], 3: [4.595, 13.15], 4: [4.328, 13.01], 5: [4.343, 13.01]}
  isolation_fig3:   {1: [0.008551, 0.2347], 2: null, 3: [68.04, 68.76], 4: [68.16, 68.79], 5: [68.24, 68.83]}
  isolation_fig14:  {1: [0.008551, 0.2347], 2: null, 3: [1.345, 5.142], 4: [1.423, 5.293], 5: [1.508, 5.379]}
# The runs of the isolation cases (concord reproduce table3): overrides of the paper scenario.
# The paper gives neither the fault that triggers the isolation nor the threshold. Its isolation
# discussion follows the high-severity runs ("a fault magnitude that exceeds f_m ... isolation
# thresholds"), so robot 2 carries 10 x f_2; the threshold is isolation.threshold's default
# (|v_xi| >= 1.5 m/s, 50 % above the leader's cruising speed), with `cut` and `instant` braking.
runs:
  isolation_fig3:
    title: "isolation of robot 2, Fig. 3 chain"
    sets: ["isolation.enabled=true", "faults.robot_scale.2=10", "topology=fig3"]
    why: "Table 3 and Fig. 13: the proposed law, robot 2's high-severity fault, isolation on, the chain"
  isolation_fig14:
    title: "isolation of robot 2, Fig. 14 topology"
    sets: ["isolation.enabled=true", "faults.robot_scale.2=10", "topology=fig14"]
    why: "Table 3 and Fig. 15: as isolation_fig3 with the added link 1 -> 3"
  isolation_fig3_stopped_broadcast:
    title: "isolation of robot 2, Fig. 3 chain, stopped_broadcast reading"
    sets: ["isolation.enabled=true", "faults.robot_scale.2=10", "topology=fig3", "isolation.reading=stopped_broadcast"]
    paper_case: isolation_fig3
    why: "the other reading of 'cutting off communication': robot 3 keeps hearing robot 2's stopped state (compared with the paper's chain row)"
