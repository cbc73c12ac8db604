parameters:
  big: 1e308
dofs: [uy, rz]
nodes:
  a: [0, 0]
  b: [1, 0]
elements:
  e: {kind: beam, nodes: [a, b], EI: big * 10, mass: 1}
