"""Finite-element soil (thesis ch. 3, §6.2): Drucker-Prager / Mohr-Coulomb elastic–perfectly-plastic material,
strip footing, plate stiffness, virtual bevameter and rigid-wheel indentation on felupe.

Importing this package is light; felupe is imported by the modules that build models.
"""
