# A cube of viscous liquid (side L = 1 mm, rho 1000, sigma of water, mu 0.2 Pa s) in air relaxes
# to a sphere of radius L (3/(4 pi))^(1/3) = 0.6204 L with the Laplace jump 2 sigma/R (3D).
# nx = 16: 8 particles along the cube side, about 10 across the sphere.
name: cube_drop
description: cube of liquid relaxing to a sphere under surface tension (3D, density ratio 833)
dimension: 3
domain: {lo: [-1.0e-3, -1.0e-3, -1.0e-3], hi: [1.0e-3, 1.0e-3, 1.0e-3], periodic: [true, true, true]}
resolution: {nx: 16, h_over_dx: 1.3, kernel: cubic_spline}
materials: {pair: water/air}
phases:
  liquid: {mu: 0.2, p_background: 100.0}
  gas: {p_background: 100.0}
bodies:
  - {name: air, shape: box, lo: [-1.0e-3, -1.0e-3, -1.0e-3], hi: [1.0e-3, 1.0e-3, 1.0e-3], phase: gas}
  - {name: cube, shape: box, lo: [-0.5e-3, -0.5e-3, -0.5e-3], hi: [0.5e-3, 0.5e-3, 0.5e-3], phase: liquid}
analysis:
  drop_check: {phase: liquid}  # R from the drop's own volume
time: {t_end: 3.0e-3}
output: {snapshots: 4, pictures: 2, color_by: phase}
