# The seed's hot-wall impact at U = 50 m/s (Yang, Kong & Liu, SPHERIC 2017, reported
# outcome: film-breakup): an iso-octane drop (D = 50 um, 20 C) in air (20 C, no vapour) hits a wall
# held at T_w = 250 C. Heat, species and evaporation on; 2D planar, x periodic.
# Domain 8 D wide and 2 D tall: the spread film stays 3 D from its periodic image's
# edge and a rebound has 1 D above the drop (the impact_outcome probe reports the
# liquid's closest approach to the lid and to the periodic edges, domain_margin, in D).
# t_end = 3 D/U. 16 particles per D; --set resolution.dx=1.5625e-6 for 32.
name: drop_impact_hot_50ms
description: iso-octane drop, 50 m/s, wall at 250 C (seed outcome film-breakup)
dimension: 2
parameters: {D: 5e-05, U: 50.0}
domain: {lo: [-0.0002, 0.0], hi: [0.0002, 0.0001], periodic: [true, false]}
resolution: {dx: 3.125e-06, h_over_dx: 1.3, kernel: cubic_spline}
materials: {pair: iso-octane/air}
# The liquid's sound speed is 20 U and both phases share a background pressure just above the
# water hammer rho_l c_l U (1.5e4 U^2 Pa), so the liquid never goes into tension; the gas keeps
# the automatic common stiffness. With 10 U and 1 kPa (the earlier setting) 19-64 % of the liquid
# went below zero pressure and the 5 m/s and 1 m/s scenes blew apart at 12 per D
# (docs/impact.md, 'Sound speeds and background pressure'; benchmarks/impact_acoustics.py).
phases:
  liquid: {p_background: 3.75e+07, sound_speed: 1000}
  gas: {p_background: 3.75e+07}
gravity: [0.0, -9.81]
bodies:
  - {name: air, shape: box, lo: [-0.0002, 0.0], hi: [0.0002, 0.0001], phase: gas, temperature: 293.15,
     fields: {Y: 0.0}}
  - {name: drop, shape: circle, center: [0.0, 3.2e-5], radius: 2.5e-5, phase: liquid,
     velocity: [0.0, -50.0], pressure: 37500752, temperature: 293.15}  # p_background + sigma/R
  - {name: wall, shape: box, role: wall, lo: [-0.0002, -1.25e-5], hi: [0.0002, 0.0], temperature: 523.15}
  - {name: lid, shape: box, role: wall, lo: [-0.0002, 0.0001], hi: [0.0002, 0.0001125]}
physics:
  # artificial viscosity: momentum.alpha auto gives 0.0103 here (the liquid's cell Reynolds number
  # U h / nu is 351 without it); at alpha 0 the drop blew apart by 0.7 us (docs/impact.md, "The 50 m/s impacts")
  momentum: {interface_repulsion: 0.14}
  # the vapour film under the drop (sub-grid: about 1.6 um, half a spacing); the Leidenfrost
  # temperature is stated, not measured: 200 C, 100 K above iso-octane's boiling point (99 C), as
  # hydrocarbons' lie tens of degrees above T_B; any value between the seed's walls (50 and 250 C)
  # gives the same six scenes
  film_boiling: {T_leidenfrost: 473.15}
  # integrated continuity in the gas too: the summation density of a fed gas (the static
  # drop's choice) next to a wall sent gas particles through the floor within 2.5 us here
  continuity: {summation: []}
analysis:
  impact_spreading: {phase: liquid}
  impact_outcome: {phase: liquid}
time: {t_end: 3e-06}
# the pictures frame the sheet and its fragments (1.75 D of the 2 D height) with the wall
output: {snapshots: 20, pictures: 6, color_by: T, view: [[-2.0e-4, -1.25e-5], [2.0e-4, 7.5e-5]]}
