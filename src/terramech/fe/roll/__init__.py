"""Rolling rigid wheel on elastoplastic soil: a plane-strain explicit material point method (design note "Large deformation")."""
