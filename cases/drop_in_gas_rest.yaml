# A circular iso-octane drop (D = 50 um) at rest in air, density ratio 577, for 10 capillary
# times sqrt(rho_l R^3 / sigma) = 10 x 24 us. Nothing should happen: no particle leaves the
# drop, the kinetic energy stays bounded, the mass centre stays put. Swap the pair with
#   --set materials.pair=water/air          (density ratio 833)
# and the formulation with
#   --set physics.momentum.pressure_form=seed --set physics.continuity.form=mass
name: drop_in_gas_rest
description: iso-octane drop at rest in air for 10 capillary times (2D)
dimension: 2
parameters: {R: 2.5e-5}
domain: {lo: [-5.0e-5, -5.0e-5], hi: [5.0e-5, 5.0e-5], periodic: [true, true]}
resolution: {nx: 40, h_over_dx: 1.3, kernel: cubic_spline}
materials: {pair: iso-octane/air}
phases:
  liquid: {p_background: 1000.0}
  gas: {p_background: 1000.0}
bodies:
  - {name: air, shape: box, lo: [-5.0e-5, -5.0e-5], hi: [5.0e-5, 5.0e-5], phase: gas}
  - {name: drop, shape: circle, center: [0.0, 0.0], radius: 2.5e-5, phase: liquid,
     pressure: 1752.0}  # p_background + sigma/R
physics:
  # a repulsion of 0.1 p_background between the phases: without it this low-viscosity drop
  # (Oh = 0.02) sheds particles into the gas within 2 capillary times (measured). Scanned on
  # this case (10 capillary times): 0.05 / 0.1 / 0.25 / 0.5 give Laplace-jump errors
  # 8.2 / 3.9 / 5.8 / 18 % and centroid drifts 1.0 / 0.003 / 1.9 / 0.5 % of R.
  momentum: {interface_repulsion: 0.1}
analysis:
  drop_check: {phase: liquid, radius: 2.5e-5}
time: {t_end: 2.4e-4}
output: {snapshots: 10, pictures: 3, color_by: phase}
