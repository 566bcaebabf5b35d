"""Parameters of the coal collision checker (the Hydra structured config of ``collision=coal``).

Lengths in metres. Only OmegaConf-friendly types and no heavy import: this module is
imported when plugins are listed and configs are composed.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass
class CoalConfig:
    """coal checker parameters (validated when the checker is built: ``tcf_coal.checker.create``)."""

    name: str = "coal"

    # GJK convergence tolerance of collision and distance queries (coal's relative
    # criterion). coal's own default, 1e-6, reports gaps up to about 1e-6 m as contact
    # (distance 0); 1e-8 resolves 1e-7 m gaps at no measurable cost.
    gjk_tolerance: float = 1e-8

    # True: distance() of overlapping shapes is minus their penetration depth (EPA).
    # False: 0.0 for every touching or overlapping pair, as the fcl checker reports.
    signed_distance: bool = True

    # A vertex set thinner than this along one of its principal axes (a flat top surface,
    # fewer than 4 points, collinear points) is padded to a slab of this thickness (m), so
    # that it has a proper 3D hull; see tcf.convex.
    min_thickness: float = 1e-5
