# A square of viscous liquid (rho 1000, sigma of water, mu 0.2 Pa s: Ohnesorge ~ 1, so it
# relaxes within a few capillary times) in air relaxes to a circle of radius L/sqrt(pi).
# Laplace jump sigma/R in 2D. Periodic box of side 2L. nx = 71 gives 40 particles across the
# circle's diameter; the default nx = 36 gives 20. mu R / sigma = 1.5 ms; the run lasts 20 of it
# (30 ms) and the probe averages the jump over its second half: at 5 ms the drop had not
# relaxed (jump 0.955 sigma/R at 20 per D, 0.98-1.00 from 15 ms on; docs/interface.md).
name: square_drop
description: square drop relaxing to a circle under surface tension (2D, density ratio 833)
dimension: 2
parameters: {L: 1.0e-3}
domain: {lo: [-1.0e-3, -1.0e-3], hi: [1.0e-3, 1.0e-3], periodic: [true, true]}
resolution: {nx: 36, h_over_dx: 1.3, kernel: cubic_spline}
materials: {pair: water/air}
phases:
  liquid: {mu: 0.2, p_background: 100.0}
  gas: {p_background: 100.0}
bodies:
  - {name: air, shape: box, lo: [-1.0e-3, -1.0e-3], hi: [1.0e-3, 1.0e-3], phase: gas}
  - {name: square, shape: box, lo: [-0.5e-3, -0.5e-3], hi: [0.5e-3, 0.5e-3], phase: liquid}
physics:
  continuity: {delta: 0.1}
analysis:
  drop_check: {phase: liquid}  # R from the drop's own volume (L/sqrt(pi) = 0.564 mm at rho0)
time: {t_end: 30.0e-3}
output: {snapshots: 10, pictures: 3, color_by: phase}
