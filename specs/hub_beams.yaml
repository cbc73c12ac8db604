# A rigid sphere with two cantilevered beam appendages (Wie & Bryson, Eqs. 1-7, Fig. 1).
# Planar bending: each beam bends in the xy-plane; the hub translates and rotates; the
# structure is free in space.  Port: hub torque -> hub angle (colocated).
name: hub_beams
description: Rigid spherical hub (radius R = P1 l, mass M = 2 P2 sigma l) with two beams of length l
units: "nondimensional: l = EI = sigma = 1; omega in sqrt(EI/(sigma l^4)); torque in EI/l"

parameters:
  P1: {default: 1.0, description: "hub radius / length of one appendage (P1 = 0: free-free beam of length 2l)"}
  P2: {default: 1.0, description: "hub mass / mass of both appendages"}
  l: {default: 1.0, description: length of one appendage}
  EI: {default: 1.0, description: bending stiffness of the appendages}
  sigma: {default: 1.0, description: mass per unit length of the appendages}

derived:
  R: P1 * l
  M: 2 * P2 * sigma * l

dofs: [uy, rz]

nodes:
  hub: [0, 0]
  root_right: [R, 0]
  tip_right: [R + l, 0]
  root_left: [-R, 0]
  tip_left: [-(R + l), 0]

elements:
  hub:
    kind: rigid_body
    node: hub
    mass: M
    inertia: {sphere: R}          # J = 2/5 M R^2
    attach: [root_right, root_left]
  right:
    kind: beam
    nodes: [root_right, tip_right]
    EI: EI
    mass: sigma
  left:
    kind: beam
    nodes: [root_left, tip_left]
    EI: EI
    mass: sigma

ports:
  hub:
    description: hub torque -> hub rotation angle
    actuator: {node: hub, dof: rz}
