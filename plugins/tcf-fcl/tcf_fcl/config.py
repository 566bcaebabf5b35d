"""Parameters of the fcl collision checker (the Hydra structured config of ``collision=fcl``).

Lengths in metres. Only OmegaConf-friendly types and no heavy import: this module is
imported when plugins are listed and configs are composed.
"""

from __future__ import annotations

from dataclasses import dataclass

GJK_SOLVERS = ("libccd", "indep")


@dataclass
class FclConfig:
    """fcl checker parameters (validated when the checker is built: ``tcf_fcl.checker.create``)."""

    name: str = "fcl"

    # FCL's narrow-phase solver of collide(): "libccd" (FCL's default; resolves gaps of 1e-7 m)
    # or "indep" (FCL's own GJK, which reports gaps below about 1e-6 m as contact).
    # distance() always uses libccd (python-fcl does not pass the solver type through).
    gjk_solver: str = "libccd"

    # A vertex set thinner than this along one of its principal axes (a flat top surface,
    # fewer than 4 points, collinear points) is padded to a slab of this thickness (m), so
    # that it has a proper 3D hull; see tcf.convex.
    min_thickness: float = 1e-5
