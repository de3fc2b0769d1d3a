# Taylor-Green vortex array, 2D periodic unit cell, Re = U L / nu = 100.
# Resolution and end time from the command line, e.g.
#   sphkit run cases/taylor_green.yaml --set resolution.nx=100 --set time.t_end=0.5
name: taylor_green
description: decaying Taylor-Green vortices; error against the analytic solution
dimension: 2
parameters: {U: 1.0, rho: 1.0}
domain: {lo: [0.0, 0.0], hi: [1.0, 1.0], periodic: [true, true]}
resolution: {nx: 50, h_over_dx: 1.3, kernel: cubic_spline}
phases:
  fluid: {rho0: 1.0, mu: 0.01}
bodies:
  - name: fluid
    shape: box
    lo: [0.0, 0.0]
    hi: [1.0, 1.0]
    phase: fluid
    velocity: ["-U*cos(2*pi*x)*sin(2*pi*y)", "U*sin(2*pi*x)*cos(2*pi*y)"]
    pressure: "-0.25*rho*U**2*(cos(4*pi*x) + cos(4*pi*y))"
physics:
  continuity: {delta: 0.1}
  momentum: {pressure_form: seed, alpha: 0.0}
  shifting: {coefficient: 2.0}
analysis:
  taylor_green: {U: 1.0, L: 1.0}
time: {t_end: 0.5}
output: {snapshots: 5, pictures: 2, color_by: speed}
