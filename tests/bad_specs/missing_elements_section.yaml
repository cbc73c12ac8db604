dofs: [uy, rz]
nodes:
  a: [0, 0]
  b: [1, 0]
