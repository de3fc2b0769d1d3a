# Regime map of an iso-octane drop (D = 50 um) hitting a wall in air: impact speed U over
# 1-50 m/s x wall temperature T_w over 50-250 C (6 x 3 = 18 points), 8 particles across the
# drop (half the scenes' resolution). Each U runs to t = 3 D/U (the points link U and t_end).
#   sphkit sweep cases/sweeps/impact_regimes.yaml --check        # validate all 18, run nothing
#   sphkit sweep cases/sweeps/impact_regimes.yaml --workers 2
#
# Base: the seed's 250 C, 5 m/s scene (cases/drop_impact/hot_5ms.yaml: heat, species,
# evaporation, the vapour-film model with its stated Leidenfrost temperature of 200 C, which
# switches itself off on the colder walls). U sets the sound speed (10 U) and t_end = 3 D/U.
# The outcome column and the map's markers come from the impact_outcome probe.
name: impact_regimes
base: ../drop_impact/hot_5ms.yaml
set:
  output.pictures: 2
  # the map in docs/ was run with the scenes' acoustic setting before stop 20 (liquid c = 10 U from
  # sound_speed_factor, 1 kPa background): kept here so that it reproduces. The scenes now set
  # c_l = 20 U and p_b = 1.5e4 U^2 Pa (docs/impact.md); a map with that needs both per point.
  phases.liquid.sound_speed: null
  phases.liquid.p_background: 1000.0
  phases.gas.p_background: 1000.0
  bodies.1.pressure: 1752.0
  resolution.dx: 6.25e-6          # 8 particles per D: a map in about half an hour on 2 cores
                                   # (the scenes' own 16 per D costs 8x)
points:                            # U (the drop's y velocity) and t_end = 3 D/U
  - {bodies.1.velocity.1: -1.0, time.t_end: 1.5e-4, physics.continuity.sound_speed_factor: 20}  # as hot_1ms.yaml
  - {bodies.1.velocity.1: -2.0, time.t_end: 7.5e-5}
  - {bodies.1.velocity.1: -5.0, time.t_end: 3.0e-5}
  - {bodies.1.velocity.1: -10.0, time.t_end: 1.5e-5}
  - {bodies.1.velocity.1: -20.0, time.t_end: 7.5e-6}
  - {bodies.1.velocity.1: -50.0, time.t_end: 3.0e-6}
grid:
  bodies.2.temperature: [323.15, 423.15, 523.15]   # T_w = 50, 150, 250 C (the wall body)
plots:
  map: {x: metric.weber, y: bodies.2.temperature, marker: outcome}
  against: bodies.1.velocity.1
