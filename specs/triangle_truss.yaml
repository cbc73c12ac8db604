# An equilateral triangular truss (Wie & Bryson, Eq. 25, Figs. 8-10): three identical beams
# of length 2l joined by ball-in-socket joints, out-of-plane bending, free in space.  Torsion
# is neglected (no GJ): with ball joints it is decoupled from bending.
# Roll: torquer and angle sensor at the centre of the rear beam (about the symmetry axis y).
# Pitch: two torquers / sensors at the centres of the side beams, each about the beam's
# in-plane normal, together a torque about the x-axis (parallel to the rear beam).
name: triangle_truss
description: Equilateral triangle of three beams (length 2l) with ball-in-socket joints
units: "nondimensional: l (half-length) = EI = sigma = 1; omega in sqrt(EI/(sigma l^4))"

parameters:
  l: {default: 1.0, description: half-length of a beam}
  EI: {default: 1.0, description: bending stiffness (out of plane)}
  sigma: {default: 1.0, description: mass per unit length}

derived:
  h: sqrt(3) * l                 # height of the triangle

dofs: [uz, rx, ry]

nodes:
  corner_left: [-l, 0]
  corner_right: [l, 0]
  apex: [0, h]
  rear_mid: [0, 0]
  right_mid: [l / 2, h / 2]
  left_mid: [-l / 2, h / 2]

elements:
  rear_1: {kind: beam, nodes: [corner_left, rear_mid], EI: EI, mass: sigma, release: {start: ball}}
  rear_2: {kind: beam, nodes: [rear_mid, corner_right], EI: EI, mass: sigma, release: {end: ball}}
  right_1: {kind: beam, nodes: [corner_right, right_mid], EI: EI, mass: sigma, release: {start: ball}}
  right_2: {kind: beam, nodes: [right_mid, apex], EI: EI, mass: sigma, release: {end: ball}}
  left_1: {kind: beam, nodes: [corner_left, left_mid], EI: EI, mass: sigma, release: {start: ball}}
  left_2: {kind: beam, nodes: [left_mid, apex], EI: EI, mass: sigma, release: {end: ball}}

ports:
  roll:
    description: torque about the symmetry axis at the rear beam's centre -> its slope there
    actuator: {node: rear_mid, dof: ry}
  pitch:
    description: two torques at the side beams' centres about their in-plane normals (sum about x)
    actuator:
      - {node: right_mid, rotation: [sqrt(3) / 2, 1 / 2, 0]}
      - {node: left_mid, rotation: [sqrt(3) / 2, -1 / 2, 0]}
