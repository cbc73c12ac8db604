dofs: [uy, rz]
nodes: [a, b]
elements:
  e: {kind: beam, nodes: [a, b], EI: 1, mass: 1}
