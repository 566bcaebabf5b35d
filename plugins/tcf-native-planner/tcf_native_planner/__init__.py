"""tcf-native-planner: an in-process optimal planner for the table-clearing domain.

The entry point ``tcf_native_planner.plugin`` registers ``planner/native``; the search
lives in :mod:`tcf_native_planner.planner`.
"""

from tcf_native_planner.config import NativeConfig

__all__ = ["NativeConfig"]
