dofs: [uy, rz]
nodes:
  a: [0, 0]
  b: [0, 0]
elements:
  e: {kind: beam, nodes: [a, b], EI: 1, mass: 1}
