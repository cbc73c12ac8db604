dofs: [uy, rz]
nodes:
  a: [0, 0]
  b: [1, 0]
  c: [2, 0]
elements:
  c1: {kind: beam_column, nodes: [a, b], EI: 1, mass: 1, compression: 1}
  c2: {kind: beam_column, nodes: [b, c], EI: 1, mass: 1, compression: 30}
supports:
  a: pinned
  c: pinned
ports:
  mid: {actuator: {node: b, dof: rz}}
