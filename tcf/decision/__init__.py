"""Deciding one iteration's action (thesis Alg. 1 lines 9-24, Alg. 2, Sec. 3.5).

- :mod:`tcf.decision.backtracking`: plan, check the reachability of the plan's first action
  only, add ``ik_unfeasible_*`` and replan (backtracking); drop objects out of reach from the
  goal (sub-goals).
- :mod:`tcf.decision.planning` and :mod:`tcf.decision.reactive`: the built-in decision
  strategies (plugin kind ``strategy``: ``symbolic``, ``grasp_only``, ``reactive``; their
  schemas in :mod:`tcf.decision.config`). They register through the ``tcf`` entry point
  ``strategies`` (:mod:`tcf.decision.plugin`) exactly as a third-party strategy would;
  select one with ``tcf strategy=NAME``.
- :mod:`tcf.decision.checks`: the physical pre-checks (``loop.checks``, in order), each
  applied to the actions whose kind names it (:meth:`tcf.actions.ActionKind.checks`), before
  the reachability plugin.
- :mod:`tcf.decision.last_resorts`: what the loop tries, in order (``loop.last_resorts``),
  when the strategy finds no feasible action.

The strategy's contract (:class:`tcf.interfaces.strategy.DecisionProblem` in,
:class:`tcf.interfaces.strategy.Decision` out) is in :mod:`tcf.interfaces.strategy`. Nothing is
imported here: the plugin entry module stays light.
"""
