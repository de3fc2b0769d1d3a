# A low-viscosity water drop (R = 0.5 mm, Oh = 0.005) in air, axisymmetric (r, z): a sphere set
# oscillating in its second mode (P2) by the potential flow u = U0 (x, y, -2 z) / R, in (r, z)
# u_r = U0 r / R, u_z = -2 U0 z / R (divergence-free with the hoop term u_r / r). The period is
# checked against Rayleigh/Lamb, omega^2 = n(n-1)(n+1)(n+2) sigma / (((n+1) rho_l + n rho_g) R^3)
# with n = 2 (2.93 ms), the damping against Lamb's (n-1)(2n+1) nu_l / R^2 (R from the drop's
# own ring volumes). z periodic; a no-slip wall closes the gas at r = 2R. Resolution:
#   --set resolution.nx=15 | 20   (particles across r in [0, 2R]: 15 / 20 per D)
name: drop_oscillation_axisymmetric
description: low-viscosity water drop oscillating in air, mode 2 (axisymmetric, density ratio 833)
dimension: axisymmetric
parameters: {R: 5.0e-4, U0: 0.1}
domain: {lo: [0.0, -1.0e-3], hi: [1.0e-3, 1.0e-3], periodic: [false, true]}
resolution: {nx: 15, h_over_dx: 1.3, kernel: cubic_spline}
materials: {pair: water/air}
bodies:
  - {name: air, shape: box, lo: [0.0, -1.0e-3], hi: [1.0e-3, 1.0e-3], phase: gas}
  - {name: drop, shape: sphere, center: [0.0, 0.0], radius: 5.0e-4, phase: liquid,
     velocity: ["U0*x/R", "-2*U0*y/R"]}
  - {name: outer_wall, shape: box, role: wall, lo: [1.0e-3, -1.0e-3], hi: [1.3e-3, 1.0e-3]}
physics:
  momentum: {wall_pressure: extrapolated}  # as in drop_at_rest_axisymmetric.yaml
  # the surface force on the liquid only: with the default (heavy) weighting the gas on the
  # axis next to a pole was drawn into the drop and the run failed at 1.5 ms (15 per D)
  surface_tension: {weighting: liquid}
analysis:
  drop_oscillation: {phase: liquid}
  drop_check: {phase: liquid}
time: {t_end: 7.0e-3}
output: {snapshots: 10, pictures: 3, color_by: phase}
