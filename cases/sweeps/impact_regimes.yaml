# Regime map of an iso-octane drop (D = 50 um) hitting a wall in air: impact speed U over
# 1-50 m/s x wall temperature T_w over 50-250 C (6 x 3 = 18 points), 16 particles across the
# drop (the base case's resolution). Each U runs to t = 3 D/U (the points link U and t_end).
#   sphkit sweep cases/sweeps/impact_regimes.yaml --check        # validate all 18, run nothing
#   sphkit sweep cases/sweeps/impact_regimes.yaml --workers 2
#
# WALL TEMPERATURE: the base case, cases/drop_impact.yaml, is isothermal today; the hot-wall
# scenes (cases/drop_impact/ on main) are being built. Until they land, the T_w axis sets the
# floor body's temperature (bodies.2.temperature) with the air and the drop at 20 C, which
# switches on sphkit's heat, species, phase change and split/merge in a scene that nobody has
# validated for hot walls (no Leidenfrost vapour-layer physics): the keys and the base are to
# be changed to the hot-wall scene's after the merge (main's cases/drop_impact/hot_*.yaml, commit
# 44786dd, hold the wall temperature in the same key, bodies.2.temperature, and U in
# bodies.1.velocity.1, with t_end = 3 D/U as here). The outcome column and the regime map's
# markers need the `outcome` metric of the impact_outcome probe (issue 11); until then the map
# marks each point by its run status.
name: impact_regimes
base: ../drop_impact.yaml
set:
  bodies.0.temperature: 293.15     # air at 20 C
  bodies.1.temperature: 293.15     # drop at 20 C
  output.pictures: 2
points:                            # U (the drop's y velocity) and t_end = 3 D/U
  - {bodies.1.velocity.1: -1.0, time.t_end: 1.5e-4}
  - {bodies.1.velocity.1: -2.0, time.t_end: 7.5e-5}
  - {bodies.1.velocity.1: -5.0, time.t_end: 3.0e-5}
  - {bodies.1.velocity.1: -10.0, time.t_end: 1.5e-5}
  - {bodies.1.velocity.1: -20.0, time.t_end: 7.5e-6}
  - {bodies.1.velocity.1: -50.0, time.t_end: 3.0e-6}
grid:
  bodies.2.temperature: [323.15, 423.15, 523.15]   # T_w = 50, 150, 250 C (the floor wall)
plots:
  map: {x: metric.weber, y: bodies.2.temperature, marker: outcome}
  against: bodies.1.velocity.1
