# The seed's cold-wall impact at U = 2 m/s (Yang, Kong & Liu, SPHERIC 2017, reported
# outcome: deposition): an iso-octane drop (D = 50 um, 20 C) in air (20 C, no vapour) hits a wall
# held at T_w = 50 C. Heat, species and evaporation on; 2D planar, x periodic.
# Domain 6 D wide and 3 D tall: the spread film stays 2 D from its periodic image's
# edge and a rebound has 2 D above the drop (the impact_outcome probe reports the
# liquid's closest approach to the lid and to the periodic edges, domain_margin, in D).
# t_end = 3 D/U. 24 particles per D, the cheapest resolution whose beta_max is within 3 % of the
# finest run (32 per D: 2.242; 24: 2.262, +0.9 %; 16: +6 to +10 %; 12: +11.5 %; docs/impact.md,
# 'beta_max with the carry at four resolutions'; 50 min on one thread on a 2-core machine);
# --set resolution.dx=3.125e-6 for 16 per D (10 min), 1.5625e-6 for 32.
name: drop_impact_cold_2ms
description: iso-octane drop, 2 m/s, wall at 50 C (seed outcome deposition)
dimension: 2
parameters: {D: 5e-05, U: 2.0}
domain: {lo: [-0.00015, 0.0], hi: [0.00015, 0.00015], periodic: [true, false]}
resolution: {dx: 2.0833333e-06, h_over_dx: 1.3, kernel: cubic_spline}
materials: {pair: iso-octane/air}
# The liquid's sound speed is 20 U and both phases share a background pressure just above the
# water hammer rho_l c_l U (1.5e4 U^2 Pa), so the liquid never goes into tension; the gas keeps
# the automatic common stiffness. With 10 U and 1 kPa (the earlier setting) 19-64 % of the liquid
# went below zero pressure and the 5 m/s and 1 m/s scenes blew apart at 12 per D
# (docs/impact.md, 'Sound speeds and background pressure'; benchmarks/impact_acoustics.py).
phases:
  liquid: {p_background: 6e+04, sound_speed: 40}
  gas: {p_background: 6e+04}
gravity: [0.0, -9.81]
bodies:
  - {name: air, shape: box, lo: [-0.00015, 0.0], hi: [0.00015, 0.00015], phase: gas, temperature: 293.15,
     fields: {Y: 0.0}}
  - {name: drop, shape: circle, center: [0.0, 3.2e-5], radius: 2.5e-5, phase: liquid,
     velocity: [0.0, -2.0], pressure: 60752, temperature: 293.15}  # p_background + sigma/R
  - {name: wall, shape: box, role: wall, lo: [-0.00015, -1.25e-5], hi: [0.00015, 0.0], temperature: 323.15}
  - {name: lid, shape: box, role: wall, lo: [-0.00015, 0.00015], hi: [0.00015, 0.0001625]}
physics:
  momentum: {interface_repulsion: 0.14}
  # integrated continuity in the gas too: the summation density of a fed gas (the static
  # drop's choice) next to a wall sent gas particles through the floor within 2.5 us here
  continuity: {summation: []}
analysis:
  impact_spreading: {phase: liquid}
  impact_outcome: {phase: liquid}
time: {t_end: 7.5e-05}
# the pictures frame the film and its rim (1.75 D of the 3 D height) with the wall
output: {snapshots: 20, pictures: 6, color_by: T, view: [[-1.5e-4, -1.25e-5], [1.5e-4, 7.5e-5]]}
