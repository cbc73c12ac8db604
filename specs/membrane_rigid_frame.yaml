# A rigid frame with a pretensioned membrane (Wie & Bryson, Eqs. 8-13, Fig. 4).
# The frame turns about a fixed roll shaft; on each side a membrane strip (width a, tension
# T0 per width, density rho0) spans from the shaft axis to the frame edge at distance l.
# The tension pulling on the rotated frame edges is a (negative) geometric stiffness of the
# frame, which flexnet adds from the strings' preload through the rigid-body attachments.
name: membrane_rigid_frame
description: Rigid frame (inertia J = r * 2/3 a rho0 l^3) carrying a pretensioned membrane, pure roll
units: "nondimensional: l = T0 = rho0 = a = 1; omega in sqrt(T0/(rho0 l^2)); torque in a T0 l"

parameters:
  r: {default: 1.0, description: "moment of inertia of the frame / moment of inertia of the blanket"}
  l: {default: 1.0, description: half length of the frame}
  a: {default: 1.0, description: width of the membrane}
  T0: {default: 1.0, description: membrane tension per unit width}
  rho0: {default: 1.0, description: membrane mass per unit area}

derived:
  J: r * 2 / 3 * a * rho0 * l**3

dofs: [uy, rz]

nodes:
  shaft: [0, 0]
  edge_right: [l, 0]
  edge_left: [-l, 0]

elements:
  frame:
    kind: rigid_body
    node: shaft
    mass: 0                      # the frame only rotates (shaft translation is supported)
    inertia: J
    attach: [edge_right, edge_left]
  blanket_right:
    kind: string
    nodes: [shaft, edge_right]
    tension: a * T0
    mass: a * rho0
  blanket_left:
    kind: string
    nodes: [shaft, edge_left]
    tension: a * T0
    mass: a * rho0

supports:
  shaft: [uy]

ports:
  roll:
    description: roll torque -> roll angle of the frame
    actuator: {node: shaft, dof: rz}
