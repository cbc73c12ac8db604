dofs: [uy, rz]
nodes:
  a: [0, 0]
  b: [1, 0]
elements:
  col: {kind: beam_column, nodes: [a, b], EI: 1, mass: 1,
        compression: 3.0}
supports:
  a: clamped
ports:
  tip: {actuator: {node: b, dof: uy}}
