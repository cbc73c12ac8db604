dofs: [uy, rz]
nodes:
  a: [0, 0]
  b: [1, 0]
  c: [3, 0]
  d: [4, 0]
elements:
  e: {kind: beam, nodes: [a, b], EI: 1, mass: 1}
  f: {kind: beam, nodes: [c, d], EI: 1, mass: 1}
