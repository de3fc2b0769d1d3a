# Vapour diffusing into air from a liquid that holds its mass fraction (the liquid has no
# D_vapour: its particles keep Y, and they couple to the gas with 2 rho_g D_g). The gas sees a
# boundary held at Y = 0.3: the erfc solution Y = 0.3 erfc(x / (2 sqrt(D t))). Measured L2
# error 4.8 / 2.4 / 1.2 % at nx = 50 / 100 / 200 (first order: the interface sits half a
# particle spacing from the held values). Before evaporation, this is the liquid side of an
# interface.
name: species_liquid_1d
description: vapour diffusing from a liquid that holds Y into air (erfc)
dimension: 1
domain: {lo: [-0.005], hi: [0.005]}
resolution: {nx: 100, h_over_dx: 1.3, kernel: cubic_spline}
phases:
  air: {rho0: 1.2, D_vapour: 2.0e-5}
  liquid: {rho0: 690.0}
bodies:
  - {name: gas, shape: box, lo: [0.0], hi: [0.005], phase: air, fields: {Y: 0.0}}
  - {name: liquid, shape: box, lo: [-0.005], hi: [0.0], phase: liquid, fields: {Y: 0.3}}
physics:
  continuity: {enabled: false}
  momentum: {enabled: false}
analysis:
  diffusion_profile: {field: Y, kind: wall, x0: 0.0, value_below: 0.3, value_above: 0.0, phase_above: air,
                      window: [0.0, 0.004], tolerance: 0.03}
time: {t_end: 0.0125}
output: {snapshots: 4, pictures: 2, color_by: Y}
