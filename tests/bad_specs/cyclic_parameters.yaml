derived:
  a1: 2 * b1
  b1: c1 + 1
  c1: a1
dofs: [uy, rz]
nodes:
  a: [0, 0]
  b: [1, 0]
elements:
  e: {kind: beam, nodes: [a, b], EI: 1, mass: 1}
