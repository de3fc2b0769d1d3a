# The main job's scene, axisymmetric (r, z): a 50 um iso-octane drop (a sphere) hits a cold
# no-slip wall at U = 2 m/s in air, isothermal at 20 C. We = 7.4, Re = 173 (table viscosity).
# The floor reaches across the axis (r < 0: wall particles are not mirrored); a wall closes the
# gas at r = 4 D and the lid 1.5 D above the floor (a multiple of dx at 8, 12, 16, 24 and 32 per
# D: at 24 per D a 1.4 D lid left the top gas row 0.1 dx under the lid and a gas particle
# crossed it). 16 particles across the drop; --set resolution.dx=2.0833333e-6 for 24.
# beta_max = 2 r_max / D against Pasandideh-Fard (1996) and Clanet (2004).
# The acoustics of the planar cold-wall scenes (cases/drop_impact/cold_2ms.yaml: the liquid's
# sound speed 20 U, a background pressure above the water hammer in both phases), the gas's
# continuity integrated, and the ring pressure force with the plain hoop divergence it is
# conjugate to (momentum.axisymmetric_pressure: ring, continuity.axis_blend: 0). Measured
# (December 22, docs/axisymmetric.md 'Results in short'): with these the run completes 3 D/U at
# 8 / 12 / 16 / 24 / 32 per D, beta_max 1.466 / 1.372 / 1.354 / 1.357 / 1.447, but realisations
# that differ only in time.cfl (0.95 / 0.9) read 1.436 at 16, 1.266 / 1.237 at 24 (in the first
# liquid is pulled up the axis into a column) and 1.379 at 32 per D: not converged, not robust.
# With the planar pressure gradient
# and the blended hoop divergence (the defaults) it goes unstable within 6 us (gas on the axis
# above the drop's top pole at 100 m/s); without the carry of enclosed gas
# (momentum.carry_inclusions: 0) 16 per D goes unstable at 5.5 us. The ring form's known cost:
# the drop at rest reads its Laplace jump 7-11 % low with it (not falling with resolution).
name: drop_impact_axisymmetric
description: iso-octane drop hitting a wall at 2 m/s (axisymmetric, isothermal, density ratio 577)
dimension: axisymmetric
parameters: {D: 5.0e-5, U: 2.0}
domain: {lo: [0.0, 0.0], hi: [2.0e-4, 7.5e-5]}
resolution: {dx: 3.125e-6, h_over_dx: 1.3, kernel: cubic_spline}
materials: {pair: iso-octane/air}
phases:
  liquid: {p_background: 6.0e+04, sound_speed: 40}
  gas: {p_background: 6.0e+04}
gravity: [0.0, -9.81]
bodies:
  - {name: air, shape: box, lo: [0.0, 0.0], hi: [2.0e-4, 7.5e-5], phase: gas}
  - {name: drop, shape: sphere, center: [0.0, 3.2e-5], radius: 2.5e-5, phase: liquid,
     velocity: [0.0, -2.0], pressure: 61504.0}  # p_background + 2 sigma/R (a sphere)
  - {name: floor, shape: box, role: wall, lo: [-1.25e-5, -1.25e-5], hi: [2.125e-4, 0.0]}
  - {name: lid, shape: box, role: wall, lo: [-1.25e-5, 7.5e-5], hi: [2.125e-4, 8.75e-5]}
  - {name: outer_wall, shape: box, role: wall, lo: [2.0e-4, 0.0], hi: [2.125e-4, 7.5e-5]}
physics:
  # the interface repulsion as in the planar case (105 Pa); the wall pressure as in the other
  # axisymmetric cases
  momentum: {interface_repulsion: 0.14, wall_pressure: extrapolated, axisymmetric_pressure: ring}
  continuity: {summation: [], axis_blend: 0}
analysis:
  impact_spreading: {phase: liquid}  # D and U from the drop body
time: {t_end: 7.5e-5}
output: {snapshots: 10, pictures: 4, color_by: phase}
