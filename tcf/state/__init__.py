"""State generation: predicates, poses and costs from object models (thesis Sec. 3.4, 4.4, Ch. 5).

Knows no collision engine: :func:`generate_state` takes any
:class:`~tcf.interfaces.collision.CollisionChecker`. Everything is in ``world``, SI units.
"""

from typing import TYPE_CHECKING

from tcf.lazy import lazy_exports

# Imported on first use, so that tcf.state.config (every command's config) costs no SciPy.
__getattr__, __dir__ = lazy_exports(__name__, {
    "config": ("StateConfig",),
    "errors": ("StateError",),
    "generator": ("StateResult", "generate_state"),
    "gripper_model": ("GripperModel",),
    "predicates": ("on_relations", "push_cost"),
})

if TYPE_CHECKING:
    from tcf.state.config import StateConfig
    from tcf.state.errors import StateError
    from tcf.state.generator import StateResult, generate_state
    from tcf.state.gripper_model import GripperModel
    from tcf.state.predicates import on_relations, push_cost

__all__ = ["GripperModel", "StateConfig", "StateError", "StateResult", "generate_state", "on_relations", "push_cost"]
