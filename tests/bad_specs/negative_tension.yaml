dofs: [uy, rz]
nodes:
  a: [0, 0]
  b: [1, 0]
elements:
  s: {kind: string, nodes: [a, b], tension: -1, mass: 1}
