# The main job's scene, axisymmetric (r, z): a 50 um iso-octane drop (a sphere) hits a cold
# no-slip wall at U = 2 m/s in air, isothermal at 20 C. We = 7.4, Re = 173 (table viscosity).
# The floor reaches across the axis (r < 0: wall particles are not mirrored); a wall closes the
# gas at r = 4 D and the lid above. 16 particles across the drop; --set resolution.dx=2.083e-6
# for 24. beta_max = 2 r_max / D against Pasandideh-Fard (1996) and Clanet (2004).
name: drop_impact_axisymmetric
description: iso-octane drop hitting a wall at 2 m/s (axisymmetric, isothermal, density ratio 577)
dimension: axisymmetric
parameters: {D: 5.0e-5, U: 2.0}
domain: {lo: [0.0, 0.0], hi: [2.0e-4, 7.0e-5]}
resolution: {dx: 3.125e-6, h_over_dx: 1.3, kernel: cubic_spline}
materials: {pair: iso-octane/air}
phases:
  liquid: {p_background: 1000.0}
  gas: {p_background: 1000.0}
gravity: [0.0, -9.81]
bodies:
  - {name: air, shape: box, lo: [0.0, 0.0], hi: [2.0e-4, 7.0e-5], phase: gas}
  - {name: drop, shape: sphere, center: [0.0, 3.2e-5], radius: 2.5e-5, phase: liquid,
     velocity: [0.0, -2.0], pressure: 2504.0}  # p_background + 2 sigma/R (a sphere)
  - {name: floor, shape: box, role: wall, lo: [-1.25e-5, -1.25e-5], hi: [2.125e-4, 0.0]}
  - {name: lid, shape: box, role: wall, lo: [-1.25e-5, 7.0e-5], hi: [2.125e-4, 8.25e-5]}
  - {name: outer_wall, shape: box, role: wall, lo: [2.0e-4, 0.0], hi: [2.125e-4, 7.0e-5]}
physics:
  # as in the planar case (its interface repulsion, 105 Pa); the wall pressure as in the other
  # axisymmetric cases
  momentum: {interface_repulsion: 0.14, wall_pressure: extrapolated}
analysis:
  impact_spreading: {phase: liquid}  # D and U from the drop body
time: {t_end: 7.5e-5}
output: {snapshots: 10, pictures: 4, color_by: phase}
