"""Export to Project Chrono's SCM deformable terrain (``chrono::vehicle::SCMTerrain``).

Chrono::Vehicle's Soil Contact Model takes its soil through

    SCMTerrain::SetSoilParameters(Bekker_Kphi, Bekker_Kc, Bekker_n, Mohr_cohesion, Mohr_friction,
                                  Janosi_shear, elastic_K, damping_R)

with, per Chrono's header ``src/chrono_vehicle/terrain/SCMTerrain.h``:

=============  ==============  ==============================================================================
argument       unit            meaning
=============  ==============  ==============================================================================
Bekker_Kphi    Pa/m^n          frictional modulus kφ of Bekker's law (= N/m^(n+2), our ``BekkerSoil.kphi``)
Bekker_Kc      Pa/m^(n-1)      cohesive modulus kc (= N/m^(n+1), our ``BekkerSoil.kc``)
Bekker_n       -               sinkage exponent n
Mohr_cohesion  Pa              cohesion c of the shear strength c + σ·tanφ
Mohr_friction  degree          friction angle φ (degrees, not radians)
Janosi_shear   m               Janosi–Hanamoto shear deformation modulus K
elastic_K      Pa/m            elastic (unloading/reloading) stiffness per unit area; Chrono asks for
                               elastic_K > Kphi; a very large value reproduces the original SCM
damping_R      Pa·s/m          vertical damping per unit area, proportional to the sinkage rate
=============  ==============  ==============================================================================

SCM evaluates σ = (Kc/b + Kphi)·zⁿ at every loaded grid node with ``1/b = perimeter/(2·area)`` of the convex hull
of the contact patch (``SCMTerrain.cpp``), i.e. b = w·ℓ/(w + ℓ) for a w × ℓ rectangle, which is smaller than the
wheel width w when the patch is short.  The forward bridge (:func:`~terramech.identify.bridges.bekker_from_soil`)
fits kc and kφ over a range of plate widths, so the size dependence SCM applies follows LSA near the fitted
width.  The elastic stiffness exported from an invariant soil is the small-sinkage slope of the LSA law,
elastic_K = lim p/z = E/(D2·ω·B·(1 − ν²)) (thesis Eq 2.25, design note §3), evaluated through the law itself.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

from ..errors import ParameterError
from ..laws import pressure as laws
from ..soil.parameters import BekkerSoil, Soil
from .bridges import BridgeResult, bekker_from_soil

#: argument order of SCMTerrain::SetSoilParameters
SCM_ARGUMENTS = ("Bekker_Kphi", "Bekker_Kc", "Bekker_n", "Mohr_cohesion", "Mohr_friction", "Janosi_shear",
                 "elastic_K", "damping_R")
#: units of those arguments as Chrono documents them
SCM_UNITS = ("Pa/m^n", "Pa/m^(n-1)", "-", "Pa", "deg", "m", "Pa/m", "Pa s/m")


@dataclass(frozen=True)
class ChronoSCMParameters:
    """The eight arguments of Chrono's ``SCMTerrain::SetSoilParameters``, in Chrono's names and units."""

    Bekker_Kphi: float
    Bekker_Kc: float
    Bekker_n: float
    Mohr_cohesion: float
    Mohr_friction: float
    Janosi_shear: float
    elastic_K: float
    damping_R: float = 0.0
    notes: tuple[str, ...] = ()

    def arguments(self) -> tuple[float, ...]:
        """The values in ``SetSoilParameters`` order."""
        return tuple(getattr(self, name) for name in SCM_ARGUMENTS)

    def to_dict(self) -> dict:
        """Name → value, plus ``units`` and ``notes``."""
        d = {k: v for k, v in asdict(self).items() if k != "notes"}
        d["units"] = dict(zip(SCM_ARGUMENTS, SCM_UNITS))
        d["notes"] = list(self.notes)
        return d

    def cpp(self, terrain: str = "terrain") -> str:
        """A C++ line for Chrono::Vehicle: ``terrain.SetSoilParameters(...);`` with the units in comments."""
        values = self.arguments()
        args = "\n".join(f"    {v:.6g}{',' if i < len(values) - 1 else ' '}  // {n} [{u}]"
                         for i, (n, u, v) in enumerate(zip(SCM_ARGUMENTS, SCM_UNITS, values)))
        return f"{terrain}.SetSoilParameters(\n{args}\n);"

    def python(self, terrain: str = "terrain") -> str:
        """The PyChrono call ``terrain.SetSoilParameters(...)`` with keyword-style comments."""
        args = "\n".join(f"    {v:.6g},  # {n} [{u}]" for n, u, v in zip(SCM_ARGUMENTS, SCM_UNITS,
                                                                         self.arguments()))
        return f"{terrain}.SetSoilParameters(\n{args}\n)"


def scm_effective_width(width: float, length: float) -> float:
    """The b SCM uses for a ``width`` × ``length`` rectangular patch: 2·area/perimeter = w·ℓ/(w + ℓ) [m]."""
    return width * length / (width + length)


def chrono_scm_parameters(bekker: BekkerSoil, *, elastic_stiffness: float, damping: float = 0.0,
                          patch_length: float | None = None, notes: tuple[str, ...] = ()) -> ChronoSCMParameters:
    """Chrono SCM arguments of a Bekker set (SI in, Chrono's units out: the friction angle in degrees).

    SCM divides Kc by b = 2·area/perimeter of the contact patch, so on a w × ℓ patch it applies
    (Kc/w + Kc/ℓ + Kphi)·zⁿ where Bekker's law (b = w) gives (kc/w + kφ)·zⁿ.  With ``patch_length = ℓ`` the
    export sets Kphi = kφ − kc/ℓ so that SCM reproduces the Bekker pressure on a patch of the Bekker set's
    width and that length (the patch length of a wheel changes with sinkage: use a typical value).

    Parameters
    ----------
    bekker : BekkerSoil
        n, kc [N/m^(n+1)], kφ [N/m^(n+2)], c [Pa], φ [rad], K [m].
    elastic_stiffness : float
        elastic_K [Pa/m], ``> 0`` (a Bekker set has none of its own; :func:`chrono_scm_from_soil` derives it
        from E).
    damping : float
        damping_R [Pa·s/m], ``>= 0`` (0: none).
    patch_length : float, optional
        Typical contact-patch length ℓ [m] for the correction above; ``None`` exports kφ unchanged.
    notes : tuple of str
        Notes to carry (the export adds its own).
    """
    if not (elastic_stiffness > 0 and math.isfinite(elastic_stiffness)):
        raise ParameterError("elastic_stiffness", elastic_stiffness, "a finite stiffness > 0 [Pa/m]")
    if not (damping >= 0 and math.isfinite(damping)):
        raise ParameterError("damping", damping, "a finite damping >= 0 [Pa s/m]")
    notes = tuple(notes)
    kphi = float(bekker.kphi)
    if patch_length is not None:
        if not (patch_length > 0 and math.isfinite(patch_length)):
            raise ParameterError("patch_length", patch_length, "a finite contact-patch length > 0 [m]")
        kphi -= bekker.kc / patch_length
        notes += (f"Kphi = kphi - kc/l = {kphi:.6g} so that SCM's b = 2A/P on a patch {patch_length:g} m long "
                  "gives the Bekker pressure",)
    if elastic_stiffness <= kphi:
        notes += (f"elastic_K = {elastic_stiffness:.4g} Pa/m is not larger than Kphi = {kphi:.4g}: Chrono "
                  "asks for elastic_K > Kphi; raise elastic_K",)
    if bekker.kc < 0:
        notes += ("Kc < 0: SCM's pressure (Kc/b + Kphi)·z^n becomes negative for patches with b < -Kc/Kphi "
                  f"= {-bekker.kc / kphi:.4g} m",)
    return ChronoSCMParameters(
        Bekker_Kphi=kphi, Bekker_Kc=float(bekker.kc), Bekker_n=float(bekker.n),
        Mohr_cohesion=float(bekker.cohesion), Mohr_friction=math.degrees(bekker.friction_angle),
        Janosi_shear=float(bekker.shear_modulus), elastic_K=float(elastic_stiffness), damping_R=float(damping),
        notes=notes)


def lsa_elastic_stiffness(soil: Soil, width: float, length: float, a0: float = 1.0) -> float:
    """Small-sinkage slope of the LSA law, lim p/z [Pa/m] = E/(D2(0)·ω·B·(1 − ν²)) (thesis Eq 2.25)."""
    z = 1e-7 * min(width, length)
    return float(laws.lsa_for_soil(z, min(width, length), max(width, length), soil, a0)) / z


def chrono_scm_from_soil(soil: Soil, width: float, length: float | None = None, *, damping: float = 0.0,
                         patch_length: float | None = None,
                         **bridge_options) -> tuple[ChronoSCMParameters, BridgeResult]:
    """Chrono SCM arguments equivalent to an invariant soil for a contact of width ``width`` [m].

    The Bekker part comes from :func:`~terramech.identify.bridges.bekker_from_soil` (``length`` and
    ``bridge_options`` are passed on), the shear part is the soil's c, φ, K, and elastic_K is
    :func:`lsa_elastic_stiffness` of the nominal plate.  ``patch_length`` is passed to
    :func:`chrono_scm_parameters` (SCM's b = 2·area/perimeter correction).

    Returns
    -------
    (ChronoSCMParameters, BridgeResult)
    """
    bridge = bekker_from_soil(soil, width, length, **bridge_options)
    plate_length = bridge.lengths[list(bridge.widths).index(min(bridge.widths, key=lambda b: abs(b - width)))]
    k_e = lsa_elastic_stiffness(soil, width, plate_length)
    note = (f"Bekker part fitted to LSA over z = {bridge.sinkage_range[0]:.4g}..{bridge.sinkage_range[1]:.4g} m "
            f"for b = {width:g} m (largest deviation {bridge.max_relative_deviation:.1%})",)
    return chrono_scm_parameters(bridge.soil, elastic_stiffness=k_e, damping=damping, patch_length=patch_length,
                                 notes=note), bridge
