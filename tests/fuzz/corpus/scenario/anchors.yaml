horizon: 20
leader: &L {mass: 0.1, u: [1, 0], x0: [0, 0, 0, 0]}
robots: {1: *L, 2: {mass: 2}}
topology: random:3
gains: published_gains.yaml
law: {name: none}
