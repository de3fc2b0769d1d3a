# Water at 300 K meets n-heptane at 400 K at x = 0 (seed table values; conductivities differ 5x).
# Exact: contact temperature T_c = (e_w 300 + e_h 400)/(e_w + e_h), e = sqrt(kappa rho C_p), and an
# erf profile on each side with that side's diffusivity. Compares the pair-conductivity means.
name: heat_interface_1d
description: 1D conduction across a material interface; two-media erf solution
dimension: 1
domain: {lo: [-0.005], hi: [0.005]}
resolution: {nx: 100, h_over_dx: 1.3, kernel: cubic_spline}
phases:
  water: {rho0: 1000.0, kappa: 0.6, cp: 4180.0}
  heptane: {rho0: 684.0, kappa: 0.12, cp: 2220.0}
bodies:
  - {name: water, shape: box, lo: [-0.005], hi: [0.0], phase: water, temperature: 300.0}
  - {name: heptane, shape: box, lo: [0.0], hi: [0.005], phase: heptane, temperature: 400.0}
physics:
  continuity: {enabled: false}
  momentum: {enabled: false}
  heat: {conductivity_mean: harmonic}
analysis:
  diffusion_profile: {field: T, kind: interface, x0: 0.0, value_below: 300.0, value_above: 400.0,
                      phase_below: water, phase_above: heptane}
time: {t_end: 1.74}
output: {snapshots: 4, pictures: 2, color_by: T}
