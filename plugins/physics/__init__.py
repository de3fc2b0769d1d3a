"""Physics plugins: each declares pair terms over relations (see sphkit.terms)."""
