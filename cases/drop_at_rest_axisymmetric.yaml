# A spherical iso-octane drop (D = 50 um) at rest in air, axisymmetric (r, z): the sphere is
# the half disc r >= 0 of the (r, z) plane, each particle a ring about the axis. For 10
# capillary times sqrt(rho_l R^3 / sigma) = 10 x 24 us from a uniform (the automatic
# background) pressure; the Laplace jump 2 sigma / R (not the cylinder's sigma / R) is found,
# not imposed. z is periodic; a no-slip wall closes the gas at r = 2R. Resolution:
#   --set resolution.nx=10 | 15 | 20   (particles across r in [0, 2R]: 10 / 15 / 20 per D)
name: drop_at_rest_axisymmetric
description: iso-octane drop at rest in air for 10 capillary times (axisymmetric)
dimension: axisymmetric
parameters: {R: 2.5e-5}
domain: {lo: [0.0, -5.0e-5], hi: [5.0e-5, 5.0e-5], periodic: [false, true]}
resolution: {nx: 20, h_over_dx: 1.3, kernel: cubic_spline}
materials: {pair: iso-octane/air}
bodies:
  - {name: air, shape: box, lo: [0.0, -5.0e-5], hi: [5.0e-5, 5.0e-5], phase: gas}
  - {name: drop, shape: sphere, center: [0.0, 0.0], radius: 2.5e-5, phase: liquid}
  - {name: outer_wall, shape: box, role: wall, lo: [5.0e-5, -5.0e-5], hi: [6.5e-5, 5.0e-5]}
physics:
  # measured: with the default `own` wall pressure the gas next to the outer wall went
  # unstable in the axisymmetric runs (a gas box at rest with a perturbation: 29 m/s and a
  # blow-up within 8 us); the Adami pressure holds it (docs/axisymmetric.md)
  momentum: {wall_pressure: extrapolated}
analysis:
  drop_check: {phase: liquid}  # R from the drop's own volume (ring volumes m/rho)
time: {t_end: 2.4e-4}
output: {snapshots: 10, pictures: 3, color_by: phase}
