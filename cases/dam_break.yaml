# Dam break, Koshizuka & Oka (1996): a water column a wide and 2a high at the left of a
# tank 4a long; the surge front Z(T) is compared with their measurements.
name: dam_break
description: 2D water column collapse; surge front against Koshizuka & Oka (1996)
dimension: 2
parameters: {a: 0.146, rho: 1000.0, g: 9.81}
domain: {lo: [0.0, 0.0], hi: [0.584, 0.438]}
resolution: {dx: 0.00365, h_over_dx: 1.3, kernel: wendland_c2}
gravity: [0.0, -9.81]
phases:
  water: {rho0: 1000.0, mu: 1.0e-3}
bodies:
  - name: water column
    shape: box
    lo: [0.0, 0.0]
    hi: [0.146, 0.292]
    phase: water
    pressure: "rho*g*(2*a - y)"
  - name: tank
    shape: container
    role: wall
    lo: [0.0, 0.0]
    hi: [0.584, 0.438]
    layers: 3
    open_sides: [top]
physics:
  continuity: {delta: 0.1}
  momentum: {pressure_form: seed, alpha: 0.05}
analysis:
  dam_break_front: {column_width: 0.146}
time: {t_end: 0.6}
output: {snapshots: 20, pictures: 4, color_by: speed}
