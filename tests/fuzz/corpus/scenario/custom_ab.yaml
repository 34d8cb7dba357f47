horizon: 5
leader:
  A: [[0, 1], [0, -1]]
  B: [[0], [1]]
  u: [1]
  x0: [0, 0]
state: {px_index: 0, vx_index: 1}
robots:
  1: {A: [[0, 1], [0, -2]], B: [[0], [0.5]], x0: [-1, 0]}
topology: chain
gains: {synthesise: {objective: min-trace}}
