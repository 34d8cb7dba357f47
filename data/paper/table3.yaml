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
