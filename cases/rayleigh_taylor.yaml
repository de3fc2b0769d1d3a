# Single-mode Rayleigh-Taylor instability (He, Chen & Zhang, JCP 152, 1999): a fluid of
# density 300 above one of 100 (Atwood number 0.5) in a box W x 4W (W = 0.25 m), periodic in
# x, no-slip walls at the bottom and top, the interface y = 2W + 0.1 W cos(2 pi x / W);
# nu = 0.00153 m^2/s in both (Re = sqrt(W g) W / nu = 256). The bubble and spike positions are
# compared with He et al.'s up to t sqrt(g/W) = 5 (analysis.rayleigh_taylor). Both start at
# the hydrostatic pressure of the flat interface; no background pressure (the automatic 0
# without surface tension): with 17.7 kPa (3 rho_h U_ref^2) the interface did not move at
# all (docs/interface.md).
name: rayleigh_taylor
description: single-mode Rayleigh-Taylor instability, Atwood 0.5, Re 256 (2D)
dimension: 2
parameters: {W: 0.25, g: 9.81, rho_h: 300.0, rho_l: 100.0}
domain: {lo: [0.0, 0.0], hi: [0.25, 1.0], periodic: [true, false]}
resolution: {dx: 0.00833333, h_over_dx: 1.3, kernel: wendland_c2}
gravity: [0.0, -9.81]
phases:
  light: {rho0: 100.0, mu: 0.153}
  heavy: {rho0: 300.0, mu: 0.459}
bodies:
  - {name: light, shape: box, lo: [0.0, 0.0], hi: [0.25, 1.0], phase: light,
     pressure: "rho_h*g*0.5 + rho_l*g*(0.5 - y)"}
  - {name: heavy, shape: box, lo: [0.0, 0.0], hi: [0.25, 1.0], phase: heavy,
     where: "y > 2*W + 0.1*W*cos(2*pi*x/W)", pressure: "rho_h*g*(1.0 - y)"}
  - {name: floor, shape: box, role: wall, lo: [0.0, -0.04], hi: [0.25, 0.0]}
  - {name: lid, shape: box, role: wall, lo: [0.0, 1.0], hi: [0.25, 1.04]}
physics:
  walls: {no_slip: true}
analysis:
  rayleigh_taylor: {light: light, width: 0.25}
time: {t_end: 0.8}
output: {snapshots: 10, pictures: 4, color_by: phase}
