# A circular iso-octane drop (D = 50 um) at rest in air, density ratio 577, for 10 capillary
# times sqrt(rho_l R^3 / sigma) = 10 x 24 us, from a uniform (the automatic background) pressure. Nothing should happen: no particle leaves the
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
bodies:
  - {name: air, shape: box, lo: [-5.0e-5, -5.0e-5], hi: [5.0e-5, 5.0e-5], phase: gas}
  - {name: drop, shape: circle, center: [0.0, 0.0], radius: 2.5e-5, phase: liquid}
analysis:
  drop_check: {phase: liquid}  # R from the drop's own volume
time: {t_end: 2.4e-4}
output: {snapshots: 10, pictures: 3, color_by: phase}
