dofs: [uy, rz]
nodes:
  a: [0, 0]
  b: [1, 0]
  c: [2, 0]
elements:
  e: {kind: beam, nodes: [a, b, c], EI: 1, mass: 1}
