"""Soil parameter identification from pressure–sinkage and shear tests."""
