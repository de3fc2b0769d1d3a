# Single gas particles enclosed in a liquid film (the air a drop traps at contact, at 24
# particles per D of the cold 2 m/s impact): iso-octane 12 dx thick sheared at 2 m/s over a
# no-slip wall, air above, four gas particles 1-3 dx above the wall. With the defaults
# (momentum.carry_inclusions, surface_tension.inclusion_size) the liquid's density stays within
# 0.6 % and the gas particles move with the liquid; with both off (--set
# physics.momentum.carry_inclusions=0 --set physics.surface_tension.inclusion_size=0) the gas
# particles reach 30-70 m/s and the liquid's density spreads 8-12 % by 10 us
# (docs/impact.md, 'Gas enclosed in the film'). 1360 particles, 20-40 s on one thread.
name: enclosed_gas
description: liquid film sheared over a wall with single gas particles enclosed in it
dimension: 2
parameters: {D: 5e-05, U: 2.0}
domain: {lo: [-4.16660e-05, -1.24998e-05], hi: [4.16660e-05, 5.83324e-05], periodic: [true, false]}
resolution: {dx: 2.0833e-06, h_over_dx: 1.3, kernel: cubic_spline}
materials: {pair: iso-octane/air}
phases:
  liquid: {p_background: 6e+04, sound_speed: 40}
  gas: {p_background: 6e+04}
gravity: [0.0, -9.81]
bodies:
  - {name: air, shape: box, lo: [-4.16660e-05, 0.0], hi: [4.16660e-05, 4.58326e-05], phase: gas, temperature: 293.15, fields: {Y: 0.0}}
  - {name: film, shape: box, lo: [-4.16660e-05, 0.0], hi: [4.16660e-05, 2.49996e-05], phase: liquid, temperature: 293.15, velocity: ["U", 0.0], pressure: 60000}
  - {name: bubble0, shape: circle, center: [-1.97913e-05, 1.04165e-06], radius: 8.33320e-07, phase: gas, temperature: 293.15, fields: {Y: 0.0}, velocity: ["U", 0.0]}
  - {name: bubble1, shape: circle, center: [1.04165e-06, 3.12495e-06], radius: 8.33320e-07, phase: gas, temperature: 293.15, fields: {Y: 0.0}, velocity: ["U", 0.0]}
  - {name: bubble2, shape: circle, center: [2.18746e-05, 5.20825e-06], radius: 8.33320e-07, phase: gas, temperature: 293.15, fields: {Y: 0.0}, velocity: ["U", 0.0]}
  - {name: bubble3, shape: circle, center: [1.14581e-05, 1.04165e-06], radius: 8.33320e-07, phase: gas, temperature: 293.15, fields: {Y: 0.0}, velocity: ["U", 0.0]}
  - {name: wall, shape: box, role: wall, lo: [-4.16660e-05, -1.24998e-05], hi: [4.16660e-05, 0.0], temperature: 293.15}
  - {name: lid, shape: box, role: wall, lo: [-4.16660e-05, 4.58326e-05], hi: [4.16660e-05, 5.83324e-05]}
physics:
  momentum: {interface_repulsion: 0.14}
  continuity: {summation: []}
  heat: {enabled: false}
  species: {enabled: false}
  phase_change: {enabled: false}
time: {t_end: 1.0e-5}
output: {snapshots: 10, pictures: 0}
