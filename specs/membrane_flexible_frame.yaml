# A flexible frame with a pretensioned membrane (Wie & Bryson, Eqs. 14-24, Fig. 6), pure roll.
# A massless rigid shaft on a fixed roll axis carries, on each side, two support booms
# (beam-columns clamped to the shaft, pinned to a tip bar of mass m0) compressed by the
# membrane tension, and a membrane strip from the shaft axis to the tip bar.
name: membrane_flexible_frame
description: Flexible frame (beam-column booms, tip bars) with a pretensioned membrane, pure roll
units: "nondimensional: l = a T0 = a rho0 = 1; omega in sqrt(T0/(rho0 l^2)); torque in EI/l"

parameters:
  m: {default: 0.2, description: "mass of a tip bar / mass of one membrane strip"}
  sigma: {default: 0.2, description: "mass of the two booms of one side / mass of one membrane strip"}
  T: {default: 2.0, description: "a T0 l^2 / (2 EI) = pi^2 * boom load / buckling load (valid below pi^2)"}

derived:
  EI: 1 / (2 * T)                # bending stiffness of one boom
  boom_mass: sigma / 2           # mass per length of one boom
  thrust: 0.5                    # each boom carries half the tension of its strip (a T0 / 2)

dofs: [uy, rz]

nodes:
  shaft: [0, 0]
  tip_right: [1, 0]
  tip_left: [-1, 0]

elements:
  boom_right_1: {kind: beam_column, nodes: [shaft, tip_right], EI: EI, mass: boom_mass, compression: thrust, release: {end: pin}}
  boom_right_2: {kind: beam_column, nodes: [shaft, tip_right], EI: EI, mass: boom_mass, compression: thrust, release: {end: pin}}
  boom_left_1: {kind: beam_column, nodes: [shaft, tip_left], EI: EI, mass: boom_mass, compression: thrust, release: {end: pin}}
  boom_left_2: {kind: beam_column, nodes: [shaft, tip_left], EI: EI, mass: boom_mass, compression: thrust, release: {end: pin}}
  blanket_right: {kind: string, nodes: [shaft, tip_right], tension: 1, mass: 1}
  blanket_left: {kind: string, nodes: [shaft, tip_left], tension: 1, mass: 1}
  tip_bar_right: {kind: point_mass, node: tip_right, mass: m}
  tip_bar_left: {kind: point_mass, node: tip_left, mass: m}

supports:
  shaft: [uy]                    # the roll axis is fixed; the (massless) shaft only rotates

ports:
  roll:
    description: roll torque on the shaft -> roll angle
    actuator: {node: shaft, dof: rz}
