horizon: 20
leader: {mass: 0.1, u: [1, 0], x0: [0, 0, 0, 0]}
robots: {1: {mass: 1}, 2: {mass: 1}}
topology: ring
gains: three_robots_gains.yaml
law: {name: hu, hu_feedforward: true}
faults: {enabled: false}
