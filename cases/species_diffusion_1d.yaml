# Water vapour (Y = 0.5) and dry air (Y = 0) meet at x = 0: species diffusion only.
# Exact: Y = 0.25 + 0.25 erf(-x / (2 sqrt(D t)))  (value_below 0.5, value_above 0).
name: species_diffusion_1d
description: 1D vapour diffusion in air; erf solution
dimension: 1
domain: {lo: [-0.005], hi: [0.005]}
resolution: {nx: 100, h_over_dx: 1.3, kernel: cubic_spline}
phases:
  air: {rho0: 1.2, D_vapour: 2.0e-5}
bodies:
  - {name: gas, shape: box, lo: [-0.005], hi: [0.005], phase: air,
     fields: {Y: "where(x < 0, 0.5, 0.0)"}}
physics:
  continuity: {enabled: false}
  momentum: {enabled: false}
analysis:
  diffusion_profile: {field: Y, kind: interface, x0: 0.0, value_below: 0.5, value_above: 0.0}
time: {t_end: 0.0125}
output: {snapshots: 4, pictures: 2, color_by: Y}
