dofs: [uy, rz]
nodes:
  a: [0, 0]
  b: [1, 0]
elements:
  e:
    <<: {EI: 1, mass: 1}
    kind: beam
    nodes: [a, b]
