# The seed's static drop: an n-heptane drop (r_0 = 50 um, 2D) evaporating in stagnant nitrogen,
# isothermal at 360 K (Y_s = 0.893 by Clausius-Clapeyron: B = ln(1/(1 - Y_s)) = 2.24, a fast
# drop), vapour held at Y_L = 0 on the circle r_L = 2.5 r_0 (physics.open_boundary: the
# reservoir r > r_L also keeps the gas at rho_0, taking out the vapour's mass). Reference: the
# 2D quasi-steady law of PHYSICS.md §7, (r_s/r_0)^2 (2 ln(r_L/r_s) + 1) = (2 ln(r_L/r_0) + 1) - 4Kt/r_0^2,
# K = (rho_g D/rho_l) B = 4.09e-8 m^2/s: (r_s/r_0)^2 = 0.5 at t = 16.4 ms. Quasi-steady holds:
# the drop's life is 10 diffusion times r_L^2/D of the gas. Seed-table properties, unscaled.
# The gas starts from the quasi-steady state: (1 - Y) = (1 - Y_s)(r/r_0)^C, C = B/ln(r_L/r_0),
# and the Stefan flow u = D C r/|r|^2. No surface tension (a drop at rest keeps its shape; the
# law has none). Splitting and merging keep particle masses in bounds (on by default here).
# 6 particles per r_0 (1296 particles, ~5 min on 2 cores); --set resolution.nx=48 for 8.
# Status (docs/evaporation_static_drop.md, section 7; anchored at the centre, the outlet's
# buffer at the free gas's density, both since December 22): the largest error of (r_s/r_0)^2
# before the law at rho_0 reaches 0.5 is 9.5 / 7.5 % at 6 / 8 per r_0 (r2_error_rho0; within 3 %
# until 8.0 / 7.8 ms), 6.5 / 5.1 % against the probe's law with the simulated gas density
# (0.961 / 0.970 rho_0): the 3 % goal is not met. Left: a gap of about 1.3 dx between the
# evaporating liquid and its gas (section 5) and the gas's 3-4 % deficit (section 6).
# Other backends: --set materials.backend=coolprop (or cantera) --set parameters.Ys=0.8946
name: static_drop
description: n-heptane drop evaporating in nitrogen (2D, isothermal 360 K) against the quasi-steady law
dimension: 2
parameters: {r0: 5.0e-5, rL: 1.25e-4, Ys: 0.89319, C: 2.441, D: 1.0e-5}
domain: {lo: [-1.5e-4, -1.5e-4], hi: [1.5e-4, 1.5e-4], periodic: [false, false]}
resolution: {nx: 36, h_over_dx: 1.3, kernel: cubic_spline}
materials: {pair: n-heptane/nitrogen}
phases:
  liquid: {sound_speed: 5.0, p_background: 10.0}
  gas: {sound_speed: 5.0, p_background: 10.0}
bodies:
  - name: nitrogen
    shape: box
    lo: [-1.5e-4, -1.5e-4]
    hi: [1.5e-4, 1.5e-4]
    phase: gas
    temperature: 360.0
    velocity: ["D * C * x / maximum(x**2 + y**2, r0**2)", "D * C * y / maximum(x**2 + y**2, r0**2)"]
    fields: {Y: "where(x**2 + y**2 < rL**2, 1 - (1 - Ys) * (sqrt(x**2 + y**2) / r0)**C, 0.0)"}
  - {name: drop, shape: circle, center: [0.0, 0.0], radius: 5.0e-5, phase: liquid, temperature: 360.0,
     velocity: [0.0, 0.0]}
physics:
  # the reference is a drop at the centre of its held circle, and nothing holds it there (no
  # surface tension, no viscous coupling across the evaporating interface): its drift off the
  # centre, 30-80 um by 17.5 ms, made it evaporate faster and hid the rate's deficit. The anchor
  # holds its centre of mass, as the fibre of a suspended drop does (docs/evaporation_static_drop.md, section 7)
  anchor: {phase: liquid}
  phase_change: {latent_heat: false}
  open_boundary: {where: "x**2 + y**2 > rL**2", hold: {Y: 0.0}, outlet: true}
  surface_tension: {enabled: false}
  momentum: {interface_repulsion: 0.0}
analysis:
  static_drop: {liquid: liquid, gas: gas, r_L: 1.25e-4, Y_L: 0.0, until: 0.5}
time: {t_end: 0.0175}
output: {snapshots: 8, pictures: 4, color_by: Y}
