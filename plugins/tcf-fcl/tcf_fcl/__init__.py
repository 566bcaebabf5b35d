"""tcf-fcl: the python-fcl collision checker of tcf (convex hulls, collision, distance).

The entry point ``tcf_fcl.plugin`` registers the backend ``collision/fcl``; python-fcl is
imported only by :mod:`tcf_fcl.checker`.
"""

from tcf_fcl.config import FclConfig

__all__ = ["FclConfig"]
