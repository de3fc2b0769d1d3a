# Air at rest at 300 K above a wall held at 500 K from t = 0 (x periodic); the top wall is
# adiabatic. Conduction into a half-space: T = 500 - 200 erf(y / (2 sqrt(alpha t))).
name: heated_wall_2d
description: gas at rest above a hot wall; erfc solution of conduction into a half-space
dimension: 2
parameters: {H: 2.0e-3}
domain: {lo: [0.0, 0.0], hi: [1.0e-3, 2.0e-3], periodic: [true, false]}
resolution: {dx: 5.0e-5, h_over_dx: 1.3, kernel: cubic_spline}
gravity: [0.0, -9.81]
phases:
  air: {rho0: 1.2, mu: 2.0e-5, kappa: 0.046, cp: 1000.0}
bodies:
  - {name: air, shape: box, lo: [0.0, 0.0], hi: [1.0e-3, 2.0e-3], phase: air,
     temperature: 300.0, pressure: "1.2*9.81*(H - y)"}
  - {name: hot wall, shape: box, role: wall, lo: [0.0, -1.5e-4], hi: [1.0e-3, 0.0],
     temperature: 500.0}
  - {name: adiabatic lid, shape: box, role: wall, lo: [0.0, 2.0e-3], hi: [1.0e-3, 2.15e-3]}
analysis:
  diffusion_profile: {field: T, kind: wall, axis: 1, x0: 0.0, value_below: 500.0,
                      value_above: 300.0, window: [0.0, 1.0e-3]}
time: {t_end: 1.63e-3}
output: {snapshots: 4, pictures: 2, color_by: T}
