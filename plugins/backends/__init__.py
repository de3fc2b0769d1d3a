"""Material backends offered through the sphkit_material_backends hook."""
