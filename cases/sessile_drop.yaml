# A half-disc of viscous liquid (rho 1000, sigma of water, mu 0.2 Pa s) on a free-slip wall in
# air (x periodic) settles to the static contact angle imposed at the wall:
#   --set physics.surface_tension.contact_angle=60   (or 90, 120)
# The angle is measured from the cap's area and height (analysis.contact_angle_check).
# Walls are 4 particle layers thick (the kernel reaches 2.6 dx).
name: sessile_drop
description: drop settling on a wall at a static contact angle (2D, density ratio 833)
dimension: 2
domain: {lo: [-1.0e-3, 0.0], hi: [1.0e-3, 0.8e-3], periodic: [true, false]}
resolution: {dx: 5.0e-5, h_over_dx: 1.3, kernel: cubic_spline}
materials: {pair: water/air}
phases:
  liquid: {mu: 0.2, p_background: 100.0}
  gas: {p_background: 100.0}
bodies:
  - {name: air, shape: box, lo: [-1.0e-3, 0.0], hi: [1.0e-3, 0.8e-3], phase: gas}
  - {name: drop, shape: circle, center: [0.0, 0.0], radius: 5.0e-4, phase: liquid}
  - {name: floor, shape: box, role: wall, lo: [-1.0e-3, -2.0e-4], hi: [1.0e-3, 0.0]}
  - {name: lid, shape: box, role: wall, lo: [-1.0e-3, 0.8e-3], hi: [1.0e-3, 1.0e-3]}
physics:
  walls: {no_slip: false}
  surface_tension: {contact_angle: 60.0}
analysis:
  contact_angle_check: {phase: liquid}
time: {t_end: 6.0e-3}
output: {snapshots: 6, pictures: 3, color_by: phase}
