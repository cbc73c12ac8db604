dofs: [uy, rz]
elements:
  e: {kind: beam, nodes: [a, b], EI: 1, mass: 1}
