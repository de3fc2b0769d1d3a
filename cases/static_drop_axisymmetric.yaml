# The seed's static drop as a sphere: an n-heptane drop (r_0 = 50 um) evaporating in stagnant
# nitrogen, axisymmetric (r, z), isothermal at 360 K (Y_s = 0.893: B = ln(1/(1 - Y_s)) = 2.24),
# vapour held at Y_L = 0 outside the sphere r_L = 2.5 r_0 (physics.open_boundary: the reservoir
# also keeps the gas at rho_0 and takes out the vapour's mass). Reference: the sphere's
# quasi-steady law with the Stefan flow (analysis.static_drop, axisymmetric):
#   s - (2/3)(r_0/r_L) s^(3/2) = 1 - (2/3)(r_0/r_L) - 2 K t / r_0^2,  s = (r_s/r_0)^2,
# K = (rho_g D / rho_l) B = 4.09e-8 m^2/s: s = 0.5 at t = 10.0 ms (the d^2-law r_s^2 = r_0^2 - 2Kt
# as r_L -> infinity). The gas starts from the quasi-steady state:
#   1 - Y = (1 - Y_s) exp(Q (1/r_0 - 1/rho)),  u = D Q / rho^2 radially,  Q = B / (1/r_0 - 1/r_L),
# rho = sqrt(r^2 + z^2). No surface tension (as the planar case). 6 particles per r_0
# (nx = 18 across r in [0, 3 r_0]); --set resolution.nx=24 for 8.
name: static_drop_axisymmetric
description: n-heptane sphere evaporating in nitrogen (axisymmetric, isothermal 360 K) against the quasi-steady law
dimension: axisymmetric
parameters: {r0: 5.0e-5, rL: 1.25e-4, Ys: 0.89319, Q: 1.8639e-4, D: 1.0e-5}
domain: {lo: [0.0, -1.5e-4], hi: [1.5e-4, 1.5e-4], periodic: [false, false]}
resolution: {nx: 18, h_over_dx: 1.3, kernel: cubic_spline}
materials: {pair: n-heptane/nitrogen}
phases:
  liquid: {sound_speed: 5.0, p_background: 10.0}
  gas: {sound_speed: 5.0, p_background: 10.0}
bodies:
  - name: nitrogen
    shape: box
    lo: [0.0, -1.5e-4]
    hi: [1.5e-4, 1.5e-4]
    phase: gas
    temperature: 360.0
    velocity: ["D * Q * x / maximum(x**2 + y**2, r0**2)**1.5", "D * Q * y / maximum(x**2 + y**2, r0**2)**1.5"]
    fields: {Y: "where(x**2 + y**2 < rL**2, 1 - (1 - Ys) * exp(Q * (1/r0 - 1/sqrt(maximum(x**2 + y**2, r0**2)))), 0.0)"}
  - {name: drop, shape: sphere, center: [0.0, 0.0], radius: 5.0e-5, phase: liquid, temperature: 360.0,
     velocity: [0.0, 0.0]}
physics:
  phase_change: {latent_heat: false}
  open_boundary: {where: "x**2 + y**2 > rL**2", hold: {Y: 0.0}, outlet: true}
  surface_tension: {enabled: false}
  momentum: {interface_repulsion: 0.0}
analysis:
  static_drop: {liquid: liquid, gas: gas, r_L: 1.25e-4, Y_L: 0.0, until: 0.5}
time: {t_end: 0.011}
output: {snapshots: 8, pictures: 4, color_by: Y}
