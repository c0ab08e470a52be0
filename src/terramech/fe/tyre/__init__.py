"""The CalculiX tyre (thesis ch. 4–5; design note finite-element.md, tyre cases 1–4).

A parametric P235/75R17 cross-section (:mod:`.geometry`), Mooney-Rivlin rubber with homogenised cord layers
(:mod:`.materials`), one serialisable :class:`~.model.TyreModel`, the ccx deck writer, runner and result parser
(:mod:`.deck`, :mod:`.ccx`, :mod:`.parse`), cyclic-symmetry modal analysis with [c, m] labels (:mod:`.modal`),
SLSQP identification against thesis Table 4.2 (:mod:`.identify`), mesh convergence (:mod:`.convergence`) and the
footprint on a rigid plane with the Cz(pressure, load) table for the pneumatic tyre (:mod:`.footprint`).

Nothing here imports ccx at import time; the runs need CalculiX's ``ccx`` on PATH (or ``$TERRAMECH_CCX``).

    >>> from terramech.fe.tyre import TyreModel, mass_properties
    >>> round(mass_properties(TyreModel()).rotary_inertia, 2)   # thesis §5.1: 1.94 kg m²
    1.95
"""

from .model import MassProperties, TyreModel, mass_properties

__all__ = ["TyreModel", "MassProperties", "mass_properties"]
