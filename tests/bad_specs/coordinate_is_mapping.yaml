dofs: [uy, rz]
nodes:
  a: [0, {x: 1}]
  b: [1, 0]
elements:
  e: {kind: beam, nodes: [a, b], EI: 1, mass: 1}
