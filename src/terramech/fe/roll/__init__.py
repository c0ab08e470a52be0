"""Rolling rigid wheel on elastoplastic soil: a plane-strain explicit material point method.

Design note "Large deformation".  Modules: :mod:`.grid` (background grid, particles), :mod:`.material` (soil,
FE-soil return mappings), :mod:`.kernels` (the MUSL step and the contact, numba and NumPy), :mod:`.contact`
(penalty Coulomb contact), :mod:`.wheel` (rigid body Newton–Euler), :mod:`.mpm` (the model), :mod:`.cases`
(column, punch, indentation, rolling: frozen inputs → results).
"""
