"""tcf-coal: the coal collision checker of tcf (convex hulls, collision, signed distance).

The entry point ``tcf_coal.plugin`` registers the backend ``collision/coal``; coal is
imported only by :mod:`tcf_coal.checker`.
"""

from tcf_coal.config import CoalConfig

__all__ = ["CoalConfig"]
