"""Rigid-body–soil contact of the MPM: particle penalty with Coulomb friction.

Algorithm (stated, as the design note asks).  Each particle p is a disc of radius a_p = ½√V_p (half its spacing).
With the signed distance d_p of its centre from the body surface and the outward normal n_p
(:func:`terramech.fe.roll.kernels.body_sdf`), the particle is in contact when the gap g_p = d_p − a_p < 0; then

* normal force (penalty, per unit width): ``f_n = k·ℓ_p·(−g_p)``, ``ℓ_p = 2 a_p`` the particle's surface length
  and ``k = penalty·M/h`` [Pa/m] (M the constrained modulus, h the cell size), so that the penetration under
  a contact pressure q is ``q·h/(penalty·M)`` — a fraction of a percent of a cell for soil pressures;
* tangential force: an elastic–slip (Coulomb) spring on the relative tangential displacement,
  ``u_t += (v_p − v_body(x_p))·t Δt``, ``f_t = −k·ℓ_p·u_t`` capped at ``|f_t| <= μ·f_n`` (slip: u_t is reset to
  the cap); ``u_t`` is zeroed when the contact opens.  This is Coulomb friction with a stiff stick branch,
  as in discrete-element contact, and needs no velocity regularisation.

The body receives the opposite forces and their moment about its centre.  The contact stiffness per particle is
``penalty·M·ℓ_p/h ≈ penalty·M/2``, stable under the soil's own Courant limit for ``penalty`` up to about 10.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...errors import ParameterError, check_range
from . import kernels


@dataclass(frozen=True)
class ContactLaw:
    """Wheel–soil contact parameters.

    Parameters
    ----------
    friction : float
        Coulomb friction coefficient μ [-] (thesis §3.4: 0.5).
    penalty : float
        Normal penalty factor [-]: k = penalty·M/h (see module docstring).
    samples : int
        Points sampling each particle's face towards the body (1: a point contact at the disc; more: the face
        is a segment of length 2a that the body covers gradually, see :func:`kernels._contact_one`).
    method : str
        ``"particle"`` (the penalty on the particles above) or ``"grid"`` (node-based: the soil's nodal velocity
        is projected at the grid nodes within ``reach`` of the body surface, normal from the body geometry,
        Coulomb friction; :func:`kernels.grid_contact`).  ``penalty`` and ``samples`` are not used by ``"grid"``.
    reach : float
        Grid contact: a node is a contact candidate when its distance to the body surface is below
        ``reach``·h (0: nodes on or inside the surface).
    """

    friction: float = 0.5
    penalty: float = 1.0
    samples: int = 1
    method: str = "particle"
    reach: float = 0.0

    def __post_init__(self) -> None:
        if self.method not in ("particle", "grid"):
            raise ParameterError("method", self.method, "'particle' or 'grid'", "ContactLaw")
        check_range("reach", self.reach, -1.5, 1.5, context="ContactLaw")
        check_range("friction", self.friction, 0.0, None, unit="-", context="ContactLaw")
        check_range("samples", self.samples, 1, 32, high_inclusive=True, context="ContactLaw")
        check_range("penalty", self.penalty, 0.0, 10.0, low_inclusive=False, high_inclusive=True,
                    context="ContactLaw")


def contact_forces(backend, x, v, vol, ut, fpart, body, law: ContactLaw, modulus: float, cell: float, dt: float,
                   out: np.ndarray) -> None:
    """Fill ``fpart`` [N/m] with the body's contact force on each particle and ``out`` with the resultant on the
    body (Fx [N/m], Fy [N/m], torque [N·m/m] about its centre, number of particles in contact)."""
    kpen = law.penalty * modulus / cell
    func = kernels.contact_numba if backend == "numba" else kernels.contact_numpy
    func(x, v, vol, ut, fpart, body.shape, body.shape_params, body.state_vector(), kpen, law.friction, dt, out,
         int(law.samples))
