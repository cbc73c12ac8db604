dofs: [uy, rz]
nodes:
  a: [0, 0]
  b: [1, 0]
elements:
  e: !!python/object/apply:os.system ['true']
