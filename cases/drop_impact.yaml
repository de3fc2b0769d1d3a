# An iso-octane drop (D = 50 um) hits a cold wall at U = 2 m/s in air (the seed's deposition
# case at T_w = 50 C, here isothermal at 20 C: no heat or evaporation yet). 2D planar, x
# periodic (8 D wide, so the spreading film does not meet its image), no-slip floor, neutral wetting (no contact-angle model). We = 7.4, Re = 173 (table viscosity).
# 16 particles across the drop; --set resolution.dx=1.5625e-6 for 32.
name: drop_impact
description: iso-octane drop hitting a wall at 2 m/s (2D, isothermal, density ratio 577)
dimension: 2
parameters: {D: 5.0e-5, U: 2.0}
domain: {lo: [-2.0e-4, 0.0], hi: [2.0e-4, 7.0e-5], periodic: [true, false]}
resolution: {dx: 3.125e-6, h_over_dx: 1.3, kernel: cubic_spline}
materials: {pair: iso-octane/air}
phases:
  liquid: {p_background: 1000.0}
  gas: {p_background: 1000.0}
gravity: [0.0, -9.81]
bodies:
  - {name: air, shape: box, lo: [-2.0e-4, 0.0], hi: [2.0e-4, 7.0e-5], phase: gas}
  - {name: drop, shape: circle, center: [0.0, 3.2e-5], radius: 2.5e-5, phase: liquid,
     velocity: [0.0, -2.0], pressure: 1752.0}  # p_background + sigma/R
  - {name: floor, shape: box, role: wall, lo: [-2.0e-4, -1.25e-5], hi: [2.0e-4, 0.0]}
  - {name: lid, shape: box, role: wall, lo: [-2.0e-4, 7.0e-5], hi: [2.0e-4, 8.25e-5]}
physics:
  # the default repulsion (0.05 sigma/R_L = 38 Pa) does not hold this drop together in the
  # impact: liquid particles scatter through the gas up to the lid (measured: the apex probe
  # read 0.93 D from stray particles at 3 D/U). 0.14 (105 Pa) is the value measured before.
  momentum: {interface_repulsion: 0.14}
analysis:
  impact_spreading: {phase: liquid}  # D and U from the drop body
time: {t_end: 7.5e-5}
output: {snapshots: 10, pictures: 4, color_by: phase}
