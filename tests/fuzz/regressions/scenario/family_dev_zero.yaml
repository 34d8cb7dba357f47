horizon: 5
leader: {mass: 0.1, u: [1, 0], x0: [0, 0, 0, 0]}
robots: {1: {mass: 0.2}}
topology: chain
gains: {family: {file: /dev/zero, draw: cycle}}
