# An n-heptane drop (r_0 = 50 um, 2D) at 300 K put into nitrogen at 600 K: it heats up by
# conduction, evaporates (the latent heat cools its surface) and its vapour diffuses out; the
# far field r > 2.5 r_0 holds T = 600 K and Y = 0 and is a pressure outlet (physics.open_boundary).
# Surface tension keeps the drop round; the sound speeds and background pressure are automatic.
# Splitting and merging keep particle masses in bounds. A stability case, not a validation: the
# gas properties are the seed's constants at 20 C (a hot gas would be lighter and conduct more).
# 6 particles per r_0, 0.5 ms (the drop heats in ~R^2/alpha_l = 30 ms: this is the onset).
name: evaporating_drop
description: n-heptane drop heating and evaporating in hot nitrogen (2D), with splitting and merging
dimension: 2
parameters: {rL: 1.25e-4}
domain: {lo: [-1.5e-4, -1.5e-4], hi: [1.5e-4, 1.5e-4]}
resolution: {nx: 36, h_over_dx: 1.3, kernel: cubic_spline}
materials: {pair: n-heptane/nitrogen}
bodies:
  - {name: nitrogen, shape: box, lo: [-1.5e-4, -1.5e-4], hi: [1.5e-4, 1.5e-4], phase: gas,
     temperature: 600.0, fields: {Y: 0.0}}
  - {name: drop, shape: circle, center: [0.0, 0.0], radius: 5.0e-5, phase: liquid, temperature: 300.0}
physics:
  open_boundary: {where: "x**2 + y**2 > rL**2", hold: {Y: 0.0, T: 600.0}, outlet: true}
time: {t_end: 5.0e-4}
output: {snapshots: 10, pictures: 4, color_by: T}
