# A water drop (R = 0.5 mm, Oh = mu / sqrt(rho sigma R) = 0.005) in air set oscillating in its
# second mode by the potential flow u = U0 (x, -y) / R, for 10 capillary times
# sqrt(rho_l R^3 / sigma) = 10 x 1.3 ms (about 4 periods). The period is checked against the
# inviscid theory for a cylinder, omega^2 = 6 sigma / ((rho_l + rho_g) R^3) (3.34 ms), with R
# from the drop's own area (analysis.drop_oscillation). The low-viscosity drop of the seed's
# fuels:
#   --set materials.pair=iso-octane/air --set time.t_end=2.14e-2   (Oh = 0.006, 10 t_c)
# and at rest with --set parameters.U0=0. The background pressure is the automatic
# 3 rho_l U_ref^2 (U_ref = sqrt(sigma / (rho_l 2R)): water 218 Pa, iso-octane 56 Pa).
name: drop_oscillation
description: low-viscosity water drop oscillating in air, mode 2 (2D, density ratio 833)
dimension: 2
parameters: {R: 5.0e-4, U0: 0.1}
domain: {lo: [-1.0e-3, -1.0e-3], hi: [1.0e-3, 1.0e-3], periodic: [true, true]}
resolution: {nx: 40, h_over_dx: 1.3, kernel: cubic_spline}
materials: {pair: water/air}
bodies:
  - {name: air, shape: box, lo: [-1.0e-3, -1.0e-3], hi: [1.0e-3, 1.0e-3], phase: gas}
  - {name: drop, shape: circle, center: [0.0, 0.0], radius: 5.0e-4, phase: liquid,
     velocity: ["U0*x/R", "-U0*y/R"]}
analysis:
  drop_oscillation: {phase: liquid}
  drop_check: {phase: liquid}
time: {t_end: 1.3e-2}
output: {snapshots: 10, pictures: 3, color_by: phase}
