horizon: 20
leader: {mass: 0.5, u: [1, 0]}
robots: {1: {mass: 1.0}, 2: {mass: 3.0}, 3: {mass: 0.8}, 4: {mass: 2.0}}
topology: {pinning: {1: 1}, edges: [[2, 1], [3, 1], [3, 2, 0.5], [4, 3]]}
gains: {family: {file: three_robots_gains.yaml, draw: cycle}}
law: {name: lv, phi: 0.5, gains_from: file}
faults: {signals: [{robot: 2, component: vx, window: [5, .inf], constant: 0.3}]}
