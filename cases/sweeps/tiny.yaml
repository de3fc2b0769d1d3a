# A 2 x 2 sweep of short, coarse Taylor-Green runs (a few seconds each once compiled): the
# tests' and the benchmark's sweep, and a demo:
#   sphkit sweep cases/sweeps/tiny.yaml --workers 2
name: tiny
base: ../taylor_green.yaml
set:
  time.t_end: 0.5
  output.pictures: 0
  output.snapshots: 2
  output.checkpoint_every: 20   # often, so that an interrupted point resumes from a checkpoint
grid:
  resolution.nx: [24, 32]
  phases.fluid.mu: [0.01, 0.02]
plots:
  map: {x: resolution.nx, y: phases.fluid.mu, marker: status}
  against: resolution.nx
