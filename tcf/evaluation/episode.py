"""An episode's result and its metrics (``summary.json``; the metrics are defined in the README).

The loop (:func:`tcf.loop.run_episode`) fills an :class:`EpisodeSummary` as it goes (its
decisions with :meth:`EpisodeSummary.add_decision`, the outcomes with
:meth:`EpisodeSummary.add_outcome`, the final ground truth with
:meth:`EpisodeSummary.read_final_places`); :meth:`EpisodeSummary.metrics` derives the
per-episode metrics, and ``tcf-bench
bench=clearing`` tabulates the keys of :data:`METRICS` over a sweep. A new episode metric is
one entry in :meth:`EpisodeSummary.metrics` and one in :data:`METRICS`.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from tcf.evaluation.places import classify

if TYPE_CHECKING:
    from tcf.execution import Outcome
    from tcf.interfaces.robot import RobotBackend
    from tcf.interfaces.strategy import Decision

log = logging.getLogger("tcf")

#: The timed subsystems of an iteration, in the order of Alg. 1 (wall-clock and simulated seconds).
SUBSYSTEMS = ("capture", "perception", "state", "planning", "reachability", "execution")

#: The keys of :meth:`EpisodeSummary.metrics`, in its order.
METRICS = ("completion", "objects_removed", "actions", "grasps", "pushes", "grasp_success_rate", "action_efficiency",
           "backtracks", "replans", "objects_lost")


@dataclass
class EpisodeSummary:
    """The result of one episode (``summary.json``; the metrics are defined in the README).

    Attributes:
        strategy: the decision strategy (``strategy=...``).
        cleared: no object is left on the table (ground truth) at the end.
        stop_reason: ``table_clear``, ``step_limit``, ``no_feasible_action``, ``time_limit``,
            ``iteration_cap``, ``capture_failed``, ``physics_error`` or ``error: ...``.
        stop_detail: the message behind ``capture_failed`` / ``physics_error`` / ``time_limit`` (else empty).
        objects_initial: objects of the scene.
        objects_removed: objects in the bin at the end (ground truth).
        objects_lost: objects that left the table without reaching the bin.
        objects_left: objects still on the table.
        out_of_reach: how many objects the last decision dropped from its goal because their
            grasp and pushes are unreachable (they are among ``objects_left``).
        iterations: iterations run; actions: executed actions by type; grasps_in_bin: grasps
            that put their object in the bin.
        backtracks: infeasible first actions over the episode; replans: planner calls beyond
            the first of each iteration; dropped: objects dropped from a goal (sub-goals).
        times: wall-clock seconds per subsystem (``capture``, ``perception``, ``state``,
            ``planning``, ``reachability``, ``execution``) and ``total``; ``sim_time`` simulated s;
            ``sim_times``: simulated seconds per subsystem (only ``execution`` advances the
            simulation; perception, state generation, planning and reachability take none).
        faults: how often each injected fault fired (``faults.*``; empty without).
        labels: scene name -> the perceived labels (``o0``..) that were that object, one list
            per iteration (ground truth, :func:`tcf.evaluation.matching.label_map`): the map
            from the names here to the labels of ``trace.json`` and ``iter_NN.png``. ``[]``:
            not seen that iteration (gone, hidden, merged into another's segment, or no
            perception); two labels: cut in two. Each iteration's reverse map (label -> scene
            name, null for a segment of no object) is ``scene_names`` in ``trace.json``.
        run_dir: the output folder.

    ``to_dict`` adds ``metrics``: ``completion`` (every object in the bin, none lost, within the
    stop rules), ``objects_removed``, ``actions`` (total), ``grasps`` (actions of the kinds that
    take their object off the table, ``removing_kinds``), ``pushes`` (the other actions),
    ``grasp_success_rate`` (grasps that put their object in the bin / grasp attempts; None
    without grasps), ``action_efficiency`` (objects removed / actions; None without actions),
    ``backtracks``, ``replans``, ``objects_lost`` (fell off the table + out of reach).
    """

    strategy: str = "symbolic"
    cleared: bool = False
    stop_reason: str = ""
    stop_detail: str = ""
    objects_initial: int = 0
    objects_removed: int = 0
    objects_lost: list[str] = field(default_factory=list)
    objects_left: list[str] = field(default_factory=list)
    out_of_reach: int = 0
    iterations: int = 0
    actions: dict[str, int] = field(default_factory=lambda: {"grasp": 0, "push": 0})
    # The kinds that take their object off the table (grasp, grasp_turned, ...): their actions are grasps.
    removing_kinds: list[str] = field(default_factory=lambda: ["grasp"])
    grasps_in_bin: int = 0
    backtracks: int = 0
    replans: int = 0
    dropped: int = 0
    times: dict[str, float] = field(default_factory=lambda: {k: 0.0 for k in SUBSYSTEMS})
    sim_time: float = 0.0
    sim_times: dict[str, float] = field(default_factory=lambda: {k: 0.0 for k in SUBSYSTEMS})
    faults: dict[str, int] = field(default_factory=dict)
    labels: dict[str, list[list[str]]] = field(default_factory=dict)
    run_dir: str = ""

    def add_decision(self, decision: Decision, superseded: bool = False) -> None:
        """Count one iteration's ``decision``: its planning and reachability seconds, backtracks and
        replans; a ``superseded`` one (a last resort decided again) counts its first planner call
        as a replan too, the final one its dropped objects and those out of reach."""
        self.times["planning"] += decision.timings["planning"]
        self.times["reachability"] += decision.timings["reachability"]
        self.backtracks += len(decision.backtracks)
        if superseded:
            self.replans += decision.replans + 1
            return
        self.replans += decision.replans
        self.dropped += len(decision.dropped)
        self.out_of_reach = sum(1 for why in decision.drop_reasons.values() if "unreachable" in why)

    def add_labels(self, iteration: int, names: dict[str, str | None]) -> None:
        """Record iteration ``iteration``'s label -> scene name map in :attr:`labels` (earlier
        iterations without one get ``[]``)."""
        for scene_name, per_iteration in self.labels.items():
            per_iteration.extend([] for _ in range(iteration - len(per_iteration)))
            per_iteration.append(sorted(label for label, n in names.items() if n == scene_name))

    def add_action(self, kind: str, removes: bool) -> None:
        """Count one executed action of ``kind``; ``removes``: the kind takes its object off the table (a grasp)."""
        self.actions[kind] = self.actions.get(kind, 0) + 1
        if removes and kind not in self.removing_kinds:
            self.removing_kinds.append(kind)

    @property
    def grasps(self) -> int:
        """Actions of the kinds that take their object off the table."""
        return sum(n for k, n in self.actions.items() if k in self.removing_kinds)

    def add_outcome(self, outcome: Outcome) -> None:
        """Count an executed action's outcome: its simulated seconds, a grasp that reached the bin."""
        self.sim_times["execution"] += outcome.sim_time
        if outcome.result == "in_bin":
            self.grasps_in_bin += 1

    def read_final_places(self, robot: RobotBackend) -> None:
        """The episode's end by ground truth: objects in the bin, lost and left, ``cleared``, and the
        simulated time; a robot that died with the episode's error leaves the counts as they are."""
        try:
            places = classify(robot) if robot.scene is not None else {}
            self.objects_removed = sum(1 for w in places.values() if w == "bin")
            self.objects_lost = sorted(n for n, w in places.items() if w == "lost")
            self.objects_left = sorted(n for n, w in places.items() if w == "table")
            self.cleared = bool(places) and not self.objects_left
            self.sim_time = float(robot.sim_time)
        except Exception as exc:  # the robot died with the error: keep what we have
            log.warning("could not read the final ground truth: %s", exc)

    def one_line(self) -> str:
        """The episode's result for the log, e.g. ``cleared, 4/5 objects in the bin, 1 lost, ...``."""
        return (f"{'cleared' if self.cleared else 'NOT cleared'}, {self.objects_removed}/{self.objects_initial} objects "
                f"in the bin, {len(self.objects_lost)} lost, {self.iterations} iterations, "
                f"{self.grasps} grasps, {sum(self.actions.values()) - self.grasps} other actions, {self.backtracks} "
                f"backtracks, {self.times['total']:.1f} s ({self.stop_reason})")

    def metrics(self) -> dict[str, Any]:
        """The per-episode metrics of the README (see the class docstring), keyed as :data:`METRICS`."""
        total = sum(self.actions.values())  # every kind's actions (a plugin's too)
        grasps = self.grasps
        pushes = total - grasps  # the actions that move an object on the table
        return {
            "completion": bool(self.objects_initial > 0 and self.objects_removed == self.objects_initial),
            "objects_removed": self.objects_removed,
            "actions": total, "grasps": grasps, "pushes": pushes,
            "grasp_success_rate": round(self.grasps_in_bin / grasps, 4) if grasps else None,
            "action_efficiency": round(self.objects_removed / total, 4) if total else None,
            "backtracks": self.backtracks, "replans": self.replans,
            "objects_lost": len(self.objects_lost) + self.out_of_reach,
        }

    def to_dict(self) -> dict[str, Any]:
        """JSON-friendly form, with ``metrics``."""
        out = dict(self.__dict__)
        out["times"] = {k: round(v, 4) for k, v in self.times.items()}
        out["sim_time"] = round(self.sim_time, 3)
        out["sim_times"] = {k: round(v, 4) for k, v in self.sim_times.items()}
        out["metrics"] = self.metrics()
        return out
