"""tcf-sapien: the SAPIEN robot backend of tcf (a Franka Panda on a table, PhysX CPU physics).

The entry point ``tcf_sapien.plugin`` registers the backend ``robot/sapien``; the engine is
imported only by :mod:`tcf_sapien.backend`.
"""

from tcf_sapien.config import SapienConfig

__all__ = ["SapienConfig"]
