"""Predictors (the ``predictor`` plugin kind, :mod:`tcf.interfaces.predictor`): ``geometric``
(tcf's rules, no look-ahead beyond them) here; ``physics`` (a PyBullet world of the perceived
models) in the tcf-pybullet plugin."""
