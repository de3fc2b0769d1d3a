# The axisymmetric impact's scene in 3D, at a coarse resolution, for comparison
# (cases/drop_impact_axisymmetric.yaml): an iso-octane drop (D = 50 um) in air hits a wall at
# 2 m/s (We = 7.4, Re = 173), isothermal. The acoustics of the planar cold-wall scenes
# (cases/drop_impact/cold_2ms.yaml: liquid sound speed 20 U, a background pressure above the
# water hammer in both phases) and the gas's continuity integrated. Domain 2.5 D square, x and
# y periodic (the spread film, beta_max ~ 1.4-1.9, keeps 0.3-0.55 D from its images), 1.5 D
# tall under a lid. The spreading probe reads the film as a disc (mean over 8 sectors of its
# largest radius about the centre of mass) and compares beta_max with the axisymmetric
# correlations (Pasandideh-Fard 1996; Clanet 2004), which this geometry is the one of.
# 8 particles per D (7200 particles, 15 min on one thread); --set resolution.dx=4.1666667e-6
# for 12 per D (23 400 particles, 73 min). Measured (December 22, docs/axisymmetric.md): at 8 per
# D the drop does not hold together (its liquid scatters into the gas; beta_max 1.936 is no
# measurement); at 12 per D beta_max 1.715 (Pasandideh-Fard -10.8 %, Clanet +15.7 %, the
# axisymmetric run at 12 per D +25 %), 100 of 920 liquid particles shed at the rim.
name: drop_impact_3d
description: iso-octane drop hitting a wall at 2 m/s (3D, isothermal, density ratio 577)
dimension: 3
parameters: {D: 5.0e-5, U: 2.0}
domain: {lo: [-6.25e-5, -6.25e-5, 0.0], hi: [6.25e-5, 6.25e-5, 7.5e-5], periodic: [true, true, false]}
resolution: {dx: 6.25e-6, h_over_dx: 1.3, kernel: cubic_spline}
materials: {pair: iso-octane/air}
phases:
  liquid: {p_background: 6.0e+04, sound_speed: 40}
  gas: {p_background: 6.0e+04}
gravity: [0.0, 0.0, -9.81]
bodies:
  - {name: air, shape: box, lo: [-6.25e-5, -6.25e-5, 0.0], hi: [6.25e-5, 6.25e-5, 7.5e-5], phase: gas}
  - {name: drop, shape: sphere, center: [0.0, 0.0, 3.2e-5], radius: 2.5e-5, phase: liquid,
     velocity: [0.0, 0.0, -2.0], pressure: 61504.0}  # p_background + 2 sigma/R (a sphere)
  - {name: floor, shape: box, role: wall, lo: [-6.25e-5, -6.25e-5, -1.875e-5], hi: [6.25e-5, 6.25e-5, 0.0]}
  - {name: lid, shape: box, role: wall, lo: [-6.25e-5, -6.25e-5, 7.5e-5], hi: [6.25e-5, 6.25e-5, 9.375e-5]}
physics:
  momentum: {interface_repulsion: 0.14}  # as in the planar and axisymmetric impacts (105 Pa)
  continuity: {summation: []}
analysis:
  impact_spreading: {phase: liquid}
time: {t_end: 7.5e-5}
output: {snapshots: 10, pictures: 4, color_by: phase}
