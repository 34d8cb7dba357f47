# Table 2 of Mohd Subha et al. (IEEE Access 2021): ISE and IAE of v_xi - v_x0 per robot,
# at "low" severity and with f_2 ten times larger ("high"). Lv's law has no "high" column.
schema: concord.paper_table/1
source: "Table 2, Adaptive law performance indices"
indices: [ise, iae]
laws:
  proposed:
    low:  {1: [0.008551, 0.2347], 2: [3.932, 12.82], 3: [4.595, 13.15], 4: [4.328, 13.01], 5: [4.343, 13.01]}
    high: {1: [0.00855, 0.2347], 2: [16.5, 25.78], 3: [17.71, 26.09], 4: [16.93, 25.95], 5: [17.01, 25.96]}
  hu:
    low:  {1: [0.01577, 0.1586], 2: [0.4548, 3.358], 3: [0.5542, 3.519], 4: [0.5853, 3.627], 5: [0.6177, 3.707]}
    high: {1: [0.01577, 0.1586], 2: [18.12, 31.38], 3: [18.45, 31.66], 4: [18.11, 31.44], 5: [18.22, 31.56]}
  lv:
    low:  {1: [0.181, 2.405], 2: [5.175, 15.55], 3: [5.868, 16.33], 4: [6.46, 17.86], 5: [6.888, 18.59]}
