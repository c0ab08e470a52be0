"""Terramechanics laws: pressure–sinkage, shear, bearing capacity, closed-form resistances (thesis ch. 2)."""
