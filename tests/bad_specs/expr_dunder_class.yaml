dofs: [uy, rz]
nodes:
  a: [0, 0]
  b: [1, 0]
elements:
  e: {kind: beam, nodes: [a, b], EI: "(1).__class__", mass: 1}
