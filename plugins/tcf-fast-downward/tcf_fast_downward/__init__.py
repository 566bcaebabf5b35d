"""tcf-fast-downward: the Fast Downward planner backend of tcf.

The entry point ``tcf_fast_downward.plugin`` registers ``planner/fast_downward``; the
planner itself lives in :mod:`tcf_fast_downward.planner`.
"""

from tcf_fast_downward.config import FastDownwardConfig

__all__ = ["FastDownwardConfig"]
