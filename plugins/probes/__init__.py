"""Validation probes: measure a run against an analytical or published answer."""
