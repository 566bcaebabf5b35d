"""tcf-pybullet: the PyBullet robot backend of tcf (a Franka Panda on a table, DIRECT mode).

The entry point ``tcf_pybullet.plugin`` registers the backend ``robot/pybullet``; the
engine is imported only by :mod:`tcf_pybullet.backend`.
"""

from tcf_pybullet.config import PybulletConfig

__all__ = ["PybulletConfig"]
