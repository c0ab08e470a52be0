"""Tyre materials: Mooney-Rivlin rubber and homogenised cord layers (thesis §4.3, Eq 4.1; design note "Cords").

CalculiX has no ``*REBAR``.  A cord layer of rebar area ``A`` [m²] at spacing ``p`` [m] is smeared into the
element row that hosts it: its equivalent thickness is ``A/p`` and its volume fraction in a host row of thickness
``t`` is ``f = (A/p)/t``.  The host row's small-strain stiffness tensor is the rubber's plus, for each cord family
with unit direction ``a``, ``f·E_cord·a⊗a⊗a⊗a`` — the stiffness an embedded rebar layer adds to its host in the
thesis's Abaqus model (appendix B1, ``*EMBEDDED ELEMENT``), where the host keeps its full volume.  The density is
likewise rubber + f·rho_cord.  The design note's ``E1 = E_cord·f + E_rubber·(1 − f)`` differs from this by
``f·E_rubber``, below 1e-3 of the cord term for these layers.

Directions are given in the cylindrical frame (1 = radial, 2 = circumferential, 3 = axial) that the deck's
``*ORIENTATION, SYSTEM=CYLINDRICAL`` sets; the cord angle is measured from the meridian (thesis: belts 70° and
110°, carcass 0°).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...errors import ParameterError, check_range


@dataclass(frozen=True)
class TyreMaterials:
    """Material data of the tyre (defaults: thesis §4.3 and §4.4, Table 4.2 optimised design variables).

    Attributes
    ----------
    c10, c01 : float
        Long-term Mooney-Rivlin constants [Pa] (thesis Eq 4.1: C10 = 1e6, C01 = 0; the thesis deck's
        ``*HYPERELASTIC, MODULI=LONG TERM``, appendix B1).
    prony_g1 : float
        Shear relaxation ratio of the rubber's one-term Prony series (thesis §4.3: g1 = 0.3, k1 = 0).  The thesis
        uses it only to turn the long-term constants into instantaneous ones, C_inst = C/(1 − g1), which its
        static and frequency analyses use (§4.3: "the instantaneous static elastic solutions were obtained");
        so do ours (:attr:`instantaneous_c10`).  The bulk modulus is unchanged (k1 = 0).
    d1 : float
        Mooney-Rivlin compressibility [1/Pa] (5.085e-8).
    rubber_density : float
        [kg/m³] (1100).
    belt_area, belt_spacing : float
        Belt rebar area [m²] and spacing [m] (Table 4.2 optimised 3.64826e-7 m², spacing 1.16 mm).
    belt_modulus, belt_density : float
        Cord Young's modulus [Pa] (172.2 GPa) and density [kg/m³] (5900).
    belt_angle : float
        Cord angle from the circumferential direction [rad] (±20°: the thesis's 70°/110° from the meridian).
    carcass_area, carcass_spacing : float
        Carcass rebar area [m²] (Table 4.2 optimised 8.01133e-8) and spacing [m] (1.0 mm).
    carcass_modulus, carcass_density : float
        [Pa] (9.87 GPa), [kg/m³] (1500).
    """

    c10: float = 1.0e6
    c01: float = 0.0
    prony_g1: float = 0.3
    d1: float = 5.085e-8
    rubber_density: float = 1100.0
    belt_area: float = 3.64826e-7
    belt_spacing: float = 1.16e-3
    belt_modulus: float = 172.2e9
    belt_density: float = 5900.0
    belt_angle: float = float(np.radians(20.0))
    carcass_area: float = 8.01133e-8
    carcass_spacing: float = 1.0e-3
    carcass_modulus: float = 9.87e9
    carcass_density: float = 1500.0

    def __post_init__(self) -> None:
        ctx = "TyreMaterials"
        check_range("c10", self.c10, 0.0, low_inclusive=False, unit="Pa", context=ctx)
        check_range("c01", self.c01, 0.0, unit="Pa", context=ctx)
        check_range("prony_g1", self.prony_g1, 0.0, 1.0, high_inclusive=False, context=ctx)
        check_range("d1", self.d1, 0.0, low_inclusive=False, unit="1/Pa", context=ctx)
        for name in ("rubber_density", "belt_area", "belt_spacing", "belt_modulus", "belt_density", "carcass_area",
                     "carcass_spacing", "carcass_modulus", "carcass_density"):
            check_range(name, getattr(self, name), 0.0, low_inclusive=False, context=ctx)
        check_range("belt_angle", self.belt_angle, 0.0, np.pi / 2, high_inclusive=True, unit="rad", context=ctx)

    @property
    def instantaneous_c10(self) -> float:
        """Instantaneous C10 = C10/(1 − g1) [Pa] (thesis §4.3), the value the analyses use."""
        return self.c10 / (1.0 - self.prony_g1)

    @property
    def instantaneous_c01(self) -> float:
        """Instantaneous C01 = C01/(1 − g1) [Pa]."""
        return self.c01 / (1.0 - self.prony_g1)

    @property
    def shear_modulus(self) -> float:
        """Instantaneous small-strain shear modulus of the rubber, 2(C10 + C01)/(1 − g1) [Pa]."""
        return 2.0 * (self.instantaneous_c10 + self.instantaneous_c01)

    @property
    def bulk_modulus(self) -> float:
        """Small-strain bulk modulus of the rubber, 2/D1 [Pa]."""
        return 2.0 / self.d1

    @property
    def belt_thickness(self) -> float:
        """Equivalent (smeared) thickness of one belt, A/spacing [m]."""
        return self.belt_area / self.belt_spacing

    @property
    def carcass_thickness(self) -> float:
        """Equivalent (smeared) thickness of the carcass ply, A/spacing [m]."""
        return self.carcass_area / self.carcass_spacing


def isotropic_tensor(shear_modulus: float, bulk_modulus: float) -> np.ndarray:
    """The 3×3×3×3 isotropic elasticity tensor C_ijkl [Pa] of shear modulus μ and bulk modulus K."""
    d = np.eye(3)
    lam = bulk_modulus - 2.0 * shear_modulus / 3.0
    return (lam * np.einsum("ij,kl->ijkl", d, d)
            + shear_modulus * (np.einsum("ik,jl->ijkl", d, d) + np.einsum("il,jk->ijkl", d, d)))


def cord_direction(meridian_rz: np.ndarray, angle_from_circumference: float) -> np.ndarray:
    """Unit cord vector in the cylindrical frame (r, theta, z) for a cord at ``angle`` [rad] from the
    circumferential direction, in the surface whose meridional tangent is ``meridian_rz`` = (dr, dz)."""
    t = np.asarray(meridian_rz, dtype=float)
    c, s = np.cos(angle_from_circumference), np.sin(angle_from_circumference)
    return np.array([s * t[0], c, s * t[1]])


def cord_tensor(direction: np.ndarray, modulus: float, fraction: float) -> np.ndarray:
    """f·E·a⊗a⊗a⊗a [Pa]: the stiffness a smeared cord family adds to its host row."""
    a = np.asarray(direction, dtype=float)
    return fraction * modulus * np.einsum("i,j,k,l->ijkl", a, a, a, a)


#: Abaqus/CalculiX ``*ELASTIC, TYPE=ANISO`` order of the 21 constants D_ijkl
ANISO_ORDER = ((0, 0, 0, 0), (0, 0, 1, 1), (1, 1, 1, 1), (0, 0, 2, 2), (1, 1, 2, 2), (2, 2, 2, 2), (0, 0, 0, 1),
               (1, 1, 0, 1), (2, 2, 0, 1), (0, 1, 0, 1), (0, 0, 0, 2), (1, 1, 0, 2), (2, 2, 0, 2), (0, 1, 0, 2),
               (0, 2, 0, 2), (0, 0, 1, 2), (1, 1, 1, 2), (2, 2, 1, 2), (0, 1, 1, 2), (0, 2, 1, 2), (1, 2, 1, 2))


def aniso_constants(tensor: np.ndarray) -> list[float]:
    """The 21 constants of ``*ELASTIC, TYPE=ANISO`` from a C_ijkl tensor [Pa]."""
    return [float(tensor[idx]) for idx in ANISO_ORDER]


@dataclass(frozen=True)
class LayerMaterial:
    """A homogenised host-row material: stiffness tensor [Pa] (cylindrical frame) and density [kg/m³]."""

    tensor: np.ndarray
    density: float


def carcass_layer(mat: TyreMaterials, meridian_rz: np.ndarray, row_thickness: float) -> LayerMaterial:
    """Carcass host row: rubber + radial cords (along the meridian) at fraction (A/p)/t."""
    if row_thickness <= 0:
        raise ParameterError("row_thickness", row_thickness, "> 0 m")
    f = mat.carcass_thickness / row_thickness
    a = cord_direction(meridian_rz, 0.5 * np.pi)  # 90° from the circumference = along the meridian
    tensor = isotropic_tensor(mat.shear_modulus, mat.bulk_modulus) + cord_tensor(a, mat.carcass_modulus, f)
    return LayerMaterial(tensor, mat.rubber_density + f * mat.carcass_density)


def belt_layer(mat: TyreMaterials, meridian_rz: np.ndarray, row_thickness: float) -> LayerMaterial:
    """Belt host row: rubber + both belts (cords at ±belt_angle to the circumference), each at (A/p)/t."""
    if row_thickness <= 0:
        raise ParameterError("row_thickness", row_thickness, "> 0 m")
    f = mat.belt_thickness / row_thickness
    tensor = isotropic_tensor(mat.shear_modulus, mat.bulk_modulus)
    for sign in (1.0, -1.0):
        tensor = tensor + cord_tensor(cord_direction(meridian_rz, sign * mat.belt_angle), mat.belt_modulus, f)
    return LayerMaterial(tensor, mat.rubber_density + 2.0 * f * mat.belt_density)


def rubber_material_lines(mat: TyreMaterials, name: str = "RUBBER") -> list[str]:
    """ccx deck lines of the rubber: Mooney-Rivlin with the instantaneous constants (thesis §4.3) and density."""
    return [f"*MATERIAL, NAME={name}", "*HYPERELASTIC, MOONEY-RIVLIN",
            f"{mat.instantaneous_c10:.9g}, {mat.instantaneous_c01:.9g}, {mat.d1:.9g}",
            "*DENSITY", f"{mat.rubber_density:.9g}"]
