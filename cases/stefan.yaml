# The Stefan problem [seed]: water at the bottom of a tube of height H = 2 mm evaporates into
# air at 20 C; above the tube (x > H) the air is held at Y = Y_H = 0 (a reservoir fixed in space,
# physics.open_boundary) and leaves through the top. Steady flux
#   mdot'' = (rho_g D_v / H) ln((1 - Y_H) / (1 - Y_s)).
# The air starts at Y_H, so the flux falls to it from above (to 5e-5 of it by t = H^2/D = 0.2 s).
# 1D with flow: the vapour's mass enters the air's continuity and the Stefan flow (1.7e-4 m/s)
# carries the air up and out; isothermal (latent heat off: the reference holds the liquid at T).
# The air starts from Y = Y_s0 (1 - x/H)^2 (saturated at the water, so the flux starts at twice
# its steady value, not at infinity). Water and air from the seed's table (Y_s = 0.01652 at
# 20 C by Clausius-Clapeyron); CoolProp (Y_s = 0.01449):
#   --set materials.backend=coolprop --set parameters.Y_s0=0.01449
# The tube is closed by walls; p_r = 1 Pa (with p_r = 0 the light gas column separates from the
# water and the flux falls 17x); the open end is the reservoir x > H (physics.open_boundary:
# Y held at 0 on its surface, and rho at rho_0 by removing the vapour's mass that arrives).
name: stefan
description: Stefan tube, water evaporating into air (1D, isothermal), steady flux against the seed's formula
dimension: 1
parameters: {H: 2.0e-3, Y_s0: 0.01652}
domain: {lo: [-5.0e-4], hi: [3.0e-3]}
resolution: {nx: 70, h_over_dx: 1.3, kernel: cubic_spline}
materials: {pair: water/air}
phases:
  liquid: {sound_speed: 1.0, p_background: 1.0}
  gas: {sound_speed: 1.0, p_background: 1.0}
bodies:
  - {name: bottom, shape: box, role: wall, lo: [-9.0e-4], hi: [-5.0e-4]}
  - {name: water, shape: box, lo: [-5.0e-4], hi: [0.0], phase: liquid, temperature: 293.15}
  - {name: air, shape: box, lo: [0.0], hi: [3.0e-3], phase: gas, temperature: 293.15,
     fields: {Y: "Y_s0 * maximum(1 - x / H, 0)**2"}}
physics:
  phase_change: {latent_heat: false}
  open_boundary: {where: "x > H", hold: {Y: 0.0}, outlet: true}
  surface_tension: {enabled: false}
  momentum: {interface_repulsion: 0.0}
analysis:
  stefan_flux: {liquid: liquid, gas: gas, mouth: 2.0e-3}
time: {t_end: 0.2}
output: {snapshots: 5, pictures: 2, color_by: Y}
