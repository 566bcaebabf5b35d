"""tcf-reachability: the reachability checkers ``ik`` (pinocchio DLS IK) and ``ompl`` (IK + OMPL path).

The entry point ``tcf_reachability.plugin`` registers both; pinocchio, coal and OMPL are
imported only by :mod:`tcf_reachability.ik` / :mod:`tcf_reachability.motion`.
"""

from tcf_reachability.config import IkConfig, OmplConfig

__all__ = ["IkConfig", "OmplConfig"]
