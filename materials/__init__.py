"""Fluid data files (the paper's table, with sources), shipped as package data."""
