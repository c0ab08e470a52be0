"""Soil parameter identification from pressure–sinkage and shear tests, and bridges between parameter sets.

- :mod:`~terramech.identify.readers`: CSV test data → :class:`PlateCurve` / :class:`ShearCurve` (units in the
  header, errors naming the line).
- :mod:`~terramech.identify.pressure`: :func:`fit_lsa`, :func:`fit_bekker`, :func:`fit_reece`.
- :mod:`~terramech.identify.shear`: :func:`fit_shear` (Janosi–Hanamoto, Wong hump, Wong–Oida).
- :mod:`~terramech.identify.result`: :class:`FitResult` (values, standard errors, correlation, residual norm,
  unidentifiable flags).
- :mod:`~terramech.identify.bridges`: invariant soil ↔ Bekker / Reece sets.
- :mod:`~terramech.identify.chrono`: Project Chrono SCM terrain parameters.

See ``docs/identification.md`` for worked examples.
"""

from .bridges import (BridgeResult, bekker_from_soil, default_sinkage_range, reece_from_soil, soil_from_bekker,
                      soil_from_reece)
from .chrono import (ChronoSCMParameters, chrono_scm_from_soil, chrono_scm_parameters, lsa_elastic_stiffness,
                     scm_effective_width)
from .pressure import fit_bekker, fit_lsa, fit_reece, predict_pressure
from .readers import (DataFileError, PlateCurve, ShearCurve, read_plate_curves, read_shear_curves,
                      write_plate_curves, write_shear_curves)
from .result import FitResult
from .shear import fit_shear, predict_shear

__all__ = [
    "BridgeResult", "bekker_from_soil", "reece_from_soil", "soil_from_bekker", "soil_from_reece",
    "default_sinkage_range", "ChronoSCMParameters", "chrono_scm_from_soil", "chrono_scm_parameters",
    "lsa_elastic_stiffness", "scm_effective_width", "fit_bekker", "fit_lsa", "fit_reece", "predict_pressure", "DataFileError",
    "PlateCurve", "ShearCurve", "read_plate_curves", "read_shear_curves", "write_plate_curves",
    "write_shear_curves", "FitResult", "fit_shear", "predict_shear",
]
