"""The stress distributions on a rigid wheel and the force integrands: the ONE place they are defined.

Every function here is a pure, vectorised NumPy function of the wheel angle θ [rad] and parameters (arrays
broadcast), so that the solver, a compiled fast kernel and the figures evaluate exactly the same model.  The
plate size used by the pressure–sinkage law is an explicit argument (``plate_b`` ≤ ``plate_l``): the solver
passes the segment length in ``segment`` mode and the contact-patch size in ``patch`` mode (design note §5.2).

Conventions (design note §1): θ is measured from the vertical through the axle, positive towards the direction
of travel; entry angle θ0 > 0, exit angle θr ≤ 0, angle of maximum normal stress θr ≤ θM ≤ θ0.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import ParameterError
from ..laws import pressure as _pressure
from ..laws import shear as _shear

#: Names of the plate pressure–sinkage laws (those of :data:`terramech.laws.pressure.PLATE_LAWS`).
PRESSURE_LAWS = tuple(_pressure.PLATE_LAWS)


def contact_angle(sinkage: Any, radius: Any) -> np.ndarray:
    """Angle θ [rad] at which a circle of radius R [m] sunk ``sinkage`` z [m] meets the surface.

    θ = acos(1 − z/R) (thesis Eq 6.5, 6.8), evaluated as 2·asin(√(z/2R)), which keeps its precision at small z.
    """
    z = np.asarray(sinkage, dtype=float)
    return 2.0 * np.arcsin(np.sqrt(np.clip(z / (2.0 * np.asarray(radius, dtype=float)), 0.0, 0.5)))


def local_sinkage(theta: Any, theta0: Any, theta_m: Any, theta_r: Any, radius: Any) -> np.ndarray:
    """Local sinkage z(θ) [m] of the two-zone Wong–Reece distribution (thesis Eq 6.3, 6.7; design note §5.5).

    Front zone θM ≤ θ ≤ θ0: z = R·(cos θ − cos θ0).  Rear zone θr ≤ θ < θM: the front-zone sinkage at the mapped
    angle θ* = θ0 − (θ − θr)/(θM − θr)·(θ0 − θM) (Wong–Reece Eq 2.28).  With θM = 0 and θr = −θ0 the front zone
    alone is the static distribution (thesis Eq 6.3).  Written with half-angle sines so that small sinkages keep
    their precision: cos a − cos b = 2·(sin²(b/2) − sin²(a/2)).
    """
    theta, theta0, theta_m, theta_r = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in
                                                            (theta, theta0, theta_m, theta_r)))
    span = theta_m - theta_r
    safe_span = np.where(span > 0.0, span, 1.0)
    mapped = theta0 - (theta - theta_r) / safe_span * (theta0 - theta_m)
    angle = np.where(theta >= theta_m, theta, mapped)
    z = 2.0 * np.asarray(radius, dtype=float) * (np.sin(0.5 * theta0) ** 2 - np.sin(0.5 * angle) ** 2)
    return np.maximum(z, 0.0)


def segment_length(theta_lo: Any, theta_hi: Any, radius: Any) -> np.ndarray:
    """Horizontal length dL = R·(sin θ_hi − sin θ_lo) [m] of the wheel segment θ_lo … θ_hi (thesis Eq 6.3).

    This is the plate size B of the ``segment`` mode (design note §5.2).
    """
    return np.asarray(radius, dtype=float) * (np.sin(theta_hi) - np.sin(theta_lo))


def patch_length(theta0: Any, theta_r: Any, radius: Any) -> np.ndarray:
    """Horizontal length ℓ = R·(sin θ0 − sin θr) [m] of the contact patch (plate of the ``patch`` mode, §5.2)."""
    return segment_length(theta_r, theta0, radius)


def plate_sides(length: Any, width: Any) -> tuple[np.ndarray, np.ndarray]:
    """(smaller side B, larger side L) [m] of a plate ``length`` × ``width``; the laws take B ≤ L."""
    length, width = np.asarray(length, dtype=float), np.asarray(width, dtype=float)
    return np.minimum(length, width), np.maximum(length, width)


@dataclass(frozen=True)
class PressureLaw:
    """A plate pressure–sinkage law bound to a soil: ``law(z, plate_b, plate_l) -> p`` [Pa].

    Parameters
    ----------
    name : str
        ``"lsa"`` (Lyasko, thesis Eq 2.25 as reconstructed in design note §3, needs a :class:`Soil`),
        ``"bekker"`` (Eq 2.6, :class:`BekkerSoil`) or ``"reece"`` (Eq 2.14, :class:`ReeceSoil`).
    soil : Soil | BekkerSoil | ReeceSoil
        The soil the law is evaluated for.
    lsa_a0 : float
        The finite-layer constant A0 of the LSA law's D2 (design note §3, default 1).
    """

    name: str
    soil: Any
    lsa_a0: float = 1.0

    def __post_init__(self) -> None:
        # the law-name and soil-kind check is the laws module's (plate_law); the wheel names its own argument
        # and says which law the given soil would go with
        have = type(self.soil).__name__
        hint = next((law for law, (_, kind) in _pressure.PLATE_LAWS.items() if type(self.soil) is kind), None)
        context = f"wheel pressure_law={self.name!r}" + (f" (a {have} goes with pressure_law={hint!r})" if hint else "")
        try:
            _pressure.plate_law(self.name, self.soil, context)
        except ParameterError as err:
            if err.name != "law":
                raise
            raise ParameterError("pressure_law", self.name, err.allowed) from None
        if not np.isfinite(self.lsa_a0) or self.lsa_a0 <= 0:
            raise ParameterError("lsa_a0", self.lsa_a0, "a finite number > 0 (design note §3: A0 = 1)")

    @property
    def max_sinkage(self) -> float:
        """Largest sinkage [m] the law allows: 0.8·H for LSA (thesis §6.2.2); unbounded for Bekker/Reece."""
        return self.soil.max_plate_sinkage if self.name == "lsa" else np.inf

    def __call__(self, z: Any, plate_b: Any, plate_l: Any) -> np.ndarray:
        if self.name == "lsa":
            return _pressure.lsa_for_soil(z, plate_b, plate_l, self.soil, a0=self.lsa_a0)
        if self.name == "bekker":
            return _pressure.bekker_for_soil(z, plate_b, self.soil)
        return _pressure.reece_for_soil(z, plate_b, self.soil)


def normal_stress(theta: Any, theta0: Any, theta_m: Any, theta_r: Any, radius: Any, plate_b: Any, plate_l: Any,
                  pressure: PressureLaw) -> np.ndarray:
    """Radial normal stress σ(θ) [Pa]: the plate law at the local sinkage (thesis Eq 6.1, 6.7; design §5.5).

    Parameters
    ----------
    theta : array
        Wheel angles [rad] where the stress is wanted.
    theta0, theta_m, theta_r : array
        Entry angle, angle of maximum stress and exit angle [rad] (broadcast against ``theta``).
    radius : float or array
        Radius of the loaded circle [m].
    plate_b, plate_l : array
        Smaller and larger plate sides [m] given to the pressure law: in ``segment`` mode B is the segment length
        :func:`segment_length` and L the wheel width; in ``patch`` mode the contact patch (:func:`plate_sides`).
    pressure : PressureLaw
        The pressure–sinkage law and its soil.
    """
    return pressure(local_sinkage(theta, theta0, theta_m, theta_r, radius), plate_b, plate_l)


def shear_stress(sigma: Any, jx: Any, jy: Any, cohesion: float, friction_angle: float, shear_modulus_x: float,
                 shear_modulus_y: float, friction_cap: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Longitudinal and lateral shear stress (τx, τy) [Pa] under combined slip (thesis Eq 2.18, 6.12, 6.18).

    The Janosi–Hanamoto law is mobilised by the resultant normalised displacement
    J = √((jx/Kx)² + (jy/Ky)²) (for Kx = Ky this is the thesis's j = √(jx² + jy²) of Eq 6.18) and the stress is
    split between x and y in proportion to the displacement components (design note §5.7); for jy = 0 it is
    exactly τx = sign(jx)·τmax·(1 − e^(−|jx|/Kx)).  τmax = c + σ·tanφ.

    Parameters
    ----------
    sigma : array
        Normal stress [Pa].
    jx, jy : array
        Longitudinal (Wong–Reece Eq 2.30) and lateral (thesis Eq 6.13) shear displacements [m].
    cohesion, friction_angle : float
        c [Pa] and φ [rad] of the soil (or of the sheared interface).
    shear_modulus_x, shear_modulus_y : float
        Kx, Ky [m].
    friction_cap : float or array, optional
        Rubber–soil friction coefficient μ: the resultant shear is limited to μ·σ (rubber surfaces, thesis
        §6.3, §6.3.3); may broadcast, ``inf`` meaning no limit.  ``None``: soil shear only.
    """
    sigma = np.asarray(sigma, dtype=float)
    ux = np.asarray(jx, dtype=float) / shear_modulus_x
    uy = np.asarray(jy, dtype=float) / shear_modulus_y
    u = np.hypot(ux, uy)
    tau = _shear.janosi_hanamoto(u, sigma, cohesion, friction_angle, 1.0)
    if friction_cap is not None:
        cap = np.asarray(friction_cap, dtype=float)
        limited = np.isfinite(cap)
        tau = np.where(limited, np.minimum(tau, np.where(limited, cap, 0.0) * sigma), tau)
    safe_u = np.where(u > 0.0, u, 1.0)
    return tau * ux / safe_u, tau * uy / safe_u


def lateral_shear_displacement(theta: Any, theta0: Any, slip: Any, slip_angle: Any, radius: Any) -> np.ndarray:
    """Lateral shear displacement j_y = R·(1 − i)·(θ0 − θ)·tan α [m] (thesis Eq 6.13)."""
    return np.asarray(radius, dtype=float) * (1.0 - np.asarray(slip, dtype=float)) * \
        (np.asarray(theta0, dtype=float) - np.asarray(theta, dtype=float)) * np.tan(slip_angle)


def longitudinal_shear_displacement(theta: Any, theta0: Any, slip: Any, radius: Any) -> np.ndarray:
    """Longitudinal shear displacement j_x [m] of a driven rigid wheel (Wong–Reece, thesis Eq 2.30)."""
    return _shear.shear_displacement(theta, theta0, slip, radius)


#: Names of the force integrands, in the order :func:`force_integrands` returns them.
INTEGRANDS = ("thrust", "compaction_resistance", "vertical_force", "torque", "lateral_force_soil")


def force_integrands(theta: Any, sigma: Any, tau_x: Any, tau_y: Any) -> dict[str, np.ndarray]:
    """Integrands f(θ) of the wheel forces, per unit R·b·dθ (design note §5.6, §5.7; thesis Eq 6.9, 6.11).

    thrust = τx·cos θ; compaction resistance = σ·sin θ; vertical force = σ·cos θ + τx·sin θ;
    torque = τx (times R for a moment); soil lateral force = τy·cos θ.
    Drawbar pull = thrust − compaction resistance.  The wheel forces are R·b·∫ f dθ over θr … θ0 (torque R²·b·∫).
    """
    c, s = np.cos(theta), np.sin(theta)
    return {
        "thrust": tau_x * c,
        "compaction_resistance": sigma * s,
        "vertical_force": sigma * c + tau_x * s,
        "torque": np.broadcast_to(tau_x, np.broadcast_shapes(np.shape(tau_x), np.shape(theta))),
        "lateral_force_soil": tau_y * c,
    }
