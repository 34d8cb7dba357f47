# Topologies: the Fig. 3 chain, Fig. 14 (chain plus 1 -> 3), a ring (1 also hears 5) and seeded
# random graphs with a spanning tree rooted at the leader; proposed and Lv's laws. 2 x 6 = 12 points.
name: topology
description: "chain (fig3), fig14, ring and random graphs with a spanning tree; proposed and lv laws, noise off"
base: ../paper/scenario.yaml
laws: [proposed, lv]
gains: fixed
set:
  faults.noise_sigma: 0
axes:
  - key: topology
    values: [fig3, fig14, ring, "random:1", "random:2", "random:3"]
