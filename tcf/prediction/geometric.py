"""``predictor=geometric``: today's rules and nothing more (the physical pre-checks and the state's
geometry already decide); it predicts nothing, so no action is rejected by a look-ahead."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from tcf.interfaces.predictor import Prediction, Predictor


@dataclass
class GeometricPredictorConfig:
    """``predictor=geometric`` has no parameters."""

    name: str = "geometric"


class GeometricPredictor(Predictor):
    """No look-ahead: every action is left to the geometric rules."""

    def predict(self, action: Any, scene: Any, gripper: Any) -> Prediction | None:
        """None: nothing to add to the geometric rules."""
        return None


def create(cfg: GeometricPredictorConfig, ctx: Any = None) -> GeometricPredictor:
    """Factory of ``predictor/geometric``."""
    return GeometricPredictor()
