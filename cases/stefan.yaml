# The Stefan problem [seed]: water at the bottom of a tube of height H evaporates into air at
# 20 C; above the tube the air holds Y = Y_H = 0 (a gas phase without D_vapour keeps its Y).
# Steady flux mdot'' = (rho_g D_v / H) ln((1 - Y_H) / (1 - Y_s)); the air starts at Y_H, so the
# flux falls to it from above (reached to 5e-5 by t = H^2/D). 1D, flow on: the vapour's mass
# enters the air's continuity and the Stefan flow (1.7e-4 m/s) carries the air up; isothermal
# (latent heat off: the reference holds the liquid at T). Water and air from the seed's table;
# the CoolProp backend: --set materials.backend=coolprop.
name: stefan
description: Stefan tube, water evaporating into air (1D, isothermal), steady flux against the seed's formula
dimension: 1
domain: {lo: [-5.0e-4], hi: [6.5e-3]}
resolution: {nx: 140, h_over_dx: 1.3, kernel: cubic_spline}
materials: {pair: water/air}
phases:
  liquid: {sound_speed: 1.0, p_background: 0.0}
  gas: {sound_speed: 1.0, p_background: 0.0}
  ambient: {rho0: 1.2, mu: 2.0e-5, sound_speed: 1.0, p_background: 0.0}
bodies:
  - {name: water, shape: box, lo: [-5.0e-4], hi: [0.0], phase: liquid, temperature: 293.15}
  - {name: tube, shape: box, lo: [0.0], hi: [2.0e-3], phase: gas, temperature: 293.15, fields: {Y: 0.0}}
  - {name: open_end, shape: box, lo: [2.0e-3], hi: [6.0e-3], phase: ambient, temperature: 293.15, fields: {Y: 0.0}}
physics:
  phase_change: {latent_heat: false}
  surface_tension: {enabled: false}
  momentum: {interface_repulsion: 0.0}
analysis:
  stefan_flux: {liquid: liquid, gas: gas, held: ambient}
time: {t_end: 0.2}
output: {snapshots: 5, pictures: 2, color_by: Y}
