"""Run outputs: HDF5 snapshots with an XDMF sidecar, summary.json, and pictures."""
