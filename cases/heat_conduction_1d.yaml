# Two halves of water at 300 K and 400 K meet at x = 0: conduction only (nothing flows).
# Exact: T = 350 + 50 erf(x / (2 sqrt(alpha t))), alpha = kappa / (rho C_p).
name: heat_conduction_1d
description: 1D conduction between two halves of one material; erf solution
dimension: 1
domain: {lo: [-0.005], hi: [0.005]}
resolution: {nx: 100, h_over_dx: 1.3, kernel: cubic_spline}
phases:
  water: {rho0: 1000.0, kappa: 0.6, cp: 4180.0}
bodies:
  - {name: slab, shape: box, lo: [-0.005], hi: [0.005], phase: water,
     temperature: "where(x < 0, 300.0, 400.0)"}
physics:
  continuity: {enabled: false}
  momentum: {enabled: false}
analysis:
  diffusion_profile: {field: T, kind: interface, x0: 0.0, value_below: 300.0, value_above: 400.0}
time: {t_end: 1.74}
output: {snapshots: 4, pictures: 2, color_by: T}
