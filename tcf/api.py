"""tcf's Python API: perceive a cloud, plan a state, run an episode, each in one call.

::

    import tcf

    seen = tcf.perceive("scan.ply", **{"input.frame": "world"})       # a cloud file
    seen = tcf.perceive(scene="thesis_fig_4_32")                      # a simulated capture
    print(seen.count, seen.facts, seen.scene_names)
    answer = tcf.plan(seen, planner="native")                         # or a tcf-plan state file
    print(answer.plan, answer.cost)
    episode = tcf.run_episode(scene="clutter", seed=5, **{"scene.num_objects": 3})
    print(episode.cleared, episode.objects_removed, episode.run_dir)

Overrides are the command line's: a keyword ``segmenter="euclidean"`` is the override
``segmenter=euclidean``; a dotted key goes through a dict, ``**{"scene.num_objects": 3}``, or as
the command line's text, ``overrides=["scene.num_objects=3"]`` (both may be given; the texts come
first). Values: ``True``/``False`` -> ``true``/``false``, ``None`` -> ``null``, lists and tuples ->
``[a,b]``, paths -> their text. A bad override or value raises a :class:`tcf.errors.TcfError`
(a :class:`tcf.errors.ConfigError` for the config) whose ``one_line()`` names the problem and the
fix, as the commands print it.

Frames and units: every position and length is in metres, in the ``world`` frame (the robot's
base frame: z up, the table top at z = 0 by default, ``scene.table.height``) unless a field says otherwise; for a cloud file given
in the ``camera`` frame without ``input.extrinsics``, the positions are in the camera frame
(:attr:`Perception.frame` says which). Times are wall-clock seconds.

The results are plain dataclasses (:class:`Perception`, :class:`PlanAnswer`,
:class:`Episode`); each keeps the full internal object (``.result``, ``.summary``) for what the
fields do not show.
"""

from __future__ import annotations

import contextlib
import time
from dataclasses import dataclass, field
from datetime import datetime
from pathlib import Path
from typing import TYPE_CHECKING, Any, Iterator, Mapping, Sequence

from tcf.errors import ConfigError, TcfError

if TYPE_CHECKING:
    from omegaconf import DictConfig

    from tcf.cloud import PointCloud
    from tcf.evaluation.episode import EpisodeSummary
    from tcf.interfaces.sensor import Capture
    from tcf.objects import ObjectModel
    from tcf.pipeline import SceneState
    from tcf.symbolic import PlanResult, SymbolicState

__all__ = ["Episode", "Perception", "PerceivedObject", "PlanAnswer", "compose", "perceive", "plan", "run_episode"]


# --- overrides and the config ---------------------------------------------------------------
def _value_text(value: Any) -> str:
    """One override value as the command line writes it (``true``, ``null``, ``[a,b]``, ``0.05``)."""
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (list, tuple)):
        return "[" + ",".join(_value_text(v) for v in value) + "]"
    if isinstance(value, Path):
        return str(value)
    if isinstance(value, str) and any(c in value for c in " ,[]{}()'\"=:"):
        return "'" + value.replace("\\", "\\\\").replace("'", "\\'") + "'"  # Hydra's quoted string
    return str(value)


def override_texts(overrides: Sequence[str] = (), options: Mapping[str, Any] | None = None) -> list[str]:
    """The command-line overrides of ``overrides`` (texts, as given) and ``options`` (key -> value).

    ``{"scene.num_objects": 3, "segmenter": "lccp"}`` -> ``["scene.num_objects=3", "segmenter=lccp"]``.
    A key that already starts with ``+``/``~`` (add/delete, Hydra's syntax) keeps it.
    """
    texts = [str(o) for o in overrides]
    for key, value in (options or {}).items():
        texts.append(f"{key}" if key.startswith("~") and value is None else f"{key}={_value_text(value)}")
    return texts


@contextlib.contextmanager
def _hydra_context() -> Iterator[None]:
    """Hydra initialized on tcf's ``conf/`` (and the plugins' schemas), the caller's Hydra restored after."""
    from hydra import initialize_config_dir
    from hydra.core.global_hydra import GlobalHydra
    from hydra.initialize import get_gh_backup, restore_gh_from_backup

    from tcf.config import CONF_DIR, register_configs
    from tcf.registry import get_registry

    register_configs(get_registry())
    outer = get_gh_backup() if GlobalHydra.instance().is_initialized() else None
    if outer is not None:  # called from inside a Hydra app: step aside, then put it back
        GlobalHydra.instance().clear()
    try:
        with initialize_config_dir(str(CONF_DIR), version_base=None, job_name="tcf-api"):
            yield
    finally:
        if outer is not None:
            restore_gh_from_backup(outer)


def compose(config_name: str = "config", overrides: Sequence[str] = (), **options: Any) -> DictConfig:
    """The composed config of a tcf command, with the command line's overrides.

    Args:
        config_name: ``config`` (``tcf``), ``perceive`` (``tcf-perceive``) or ``plan`` (``tcf-plan``).
        overrides: command-line override texts, e.g. ``["scene=clutter", "scene.num_objects=3"]``.
        **options: more overrides as key -> value (see the module docstring).

    Raises:
        ConfigError: an unknown group option, key or plugin, or a value of the wrong type; the
            message is the one line the commands print.
    """
    from omegaconf import OmegaConf

    from tcf.app import describe_error
    from tcf.registry import get_registry

    if not isinstance(config_name, str):  # compose(["scene=clutter"]) failed deep inside Hydra
        raise ConfigError(f"compose's config_name must be a command's config name, got {config_name!r}",
                          "pass the overrides by keyword: tcf.compose(overrides=[...]) or tcf.compose(scene='clutter')")
    texts = override_texts(overrides, options)
    try:
        with _hydra_context():
            from hydra import compose as hydra_compose

            cfg = hydra_compose(config_name, overrides=texts)
        OmegaConf.resolve(cfg)  # a bad interpolation fails here, not halfway through a run
    except TcfError:
        raise
    except Exception as exc:  # Hydra's and OmegaConf's errors -> the commands' one line
        line = describe_error(exc, get_registry())
        problem, _, fix = line.partition(" (fix: ")
        raise ConfigError(problem, fix[:-1] if fix.endswith(")") else "check the overrides (`tcf --help`)") from exc
    return cfg


# --- results --------------------------------------------------------------------------------
@dataclass(frozen=True)
class PerceivedObject:
    """One object perception found (thesis Sec. 4.4.1), modelled as a box on the table.

    Attributes:
        name: ``o0``, ``o1``, ... (labelled afresh by each perception; ``scene_name`` says which
            scene object it is when ground truth is known).
        scene_name: the scene object it lies in (ground truth of a simulated capture,
            :func:`tcf.evaluation.matching.match_object`), None without ground truth or when
            it matches none. Two objects with one scene name: perception cut that object in two.
        num_points: points of its segment.
        centroid: (x, y, z) m, :attr:`Perception.frame`: the barycentre of its points and their
            projections onto the table (Fig. 5.1).
        top_centroid: (x, y, z) m: the centroid of its top surface (the grasp reference).
        box_dims: (along dir1, along dir3, height) m: its oriented box.
        top_height: m above the table plane: its highest point.
        directions: ``dir1``..``dir4`` -> unit (x, y, z) pushing directions on the table plane.
    """

    name: str
    scene_name: str | None
    num_points: int
    centroid: tuple[float, float, float]
    top_centroid: tuple[float, float, float]
    box_dims: tuple[float, float, float]
    top_height: float
    directions: dict[str, tuple[float, float, float]]

    @classmethod
    def of(cls, obj: ObjectModel, scene_name: str | None = None) -> PerceivedObject:
        """The API's view of a :class:`tcf.objects.ObjectModel` (arrays as float tuples)."""
        d = obj.to_dict()
        return cls(
            name=obj.name, scene_name=scene_name, num_points=d["num_points"], centroid=tuple(d["centroid"]),
            top_centroid=tuple(d["top_centroid"]), box_dims=tuple(d["box_dims"]), top_height=d["top_height"],
            directions={k: tuple(v) for k, v in d["directions"].items()},
        )


@dataclass(frozen=True)
class Perception:
    """What :func:`perceive` found: the table, the objects and the symbolic state (Ch. 4).

    Attributes:
        objects: the perceived objects, ``o0..`` in order.
        facts: the true predicates as PDDL text, sorted (``(on o1 o0)``, ``(block_grasp o0 o1)``,
            ``(block_push o2 o0 dir1)``...); empty for a bare table.
        push_lengths: ``"o0 dir1"`` -> m the push must move the object to make it graspable.
        push_costs: ``"o0 dir1"`` -> the push's cost in the planning problem (push steps).
        plane: (a, b, c, d) of the table plane ``a x + b y + c z + d = 0`` in :attr:`frame`, (a, b, c)
            the unit normal pointing up.
        frame: the frame of every position: ``world``, or the cloud file's ``input.frame``.
        table_points: input points labelled table.
        warnings: codes of the table checks that failed (``docs/perception.md``), empty when plausible.
        source: where the cloud came from (file, scene and sensor, frame).
        seconds: wall-clock s of the whole call (capture or read, perception, state).
        state: the :class:`tcf.symbolic.SymbolicState` to plan (``tcf.plan(perception)`` takes it);
            None for a bare table.
        result: the full :class:`tcf.pipeline.SceneState` (point arrays, labels per point, timings).
    """

    objects: list[PerceivedObject]
    facts: list[str]
    push_lengths: dict[str, float]
    push_costs: dict[str, int]
    plane: tuple[float, float, float, float]
    frame: str
    table_points: int
    warnings: list[str]
    source: dict[str, Any]
    seconds: float
    state: SymbolicState | None = field(repr=False)
    result: SceneState = field(repr=False)

    @property
    def count(self) -> int:
        """How many objects perception found."""
        return len(self.objects)

    @property
    def scene_names(self) -> dict[str, str | None]:
        """Label -> scene object (``{"o0": "thesis_o2", ...}``; None where unknown)."""
        return {o.name: o.scene_name for o in self.objects}


@dataclass(frozen=True)
class PlanAnswer:
    """What :func:`plan` answered.

    Attributes:
        plan: the ground actions in order (``(push o2 dir1)``, ``(grasp o2)``...), None when unsolved.
        cost: the plan's cost (push steps + grasps, Sec. 3.4.3), checked against the domain; None unsolved.
        status: ``solved``, ``unsolvable`` or ``timeout``.
        planner: the planner backend's name.
        seconds: wall-clock s of the planner's call.
        objects: the state's objects; goal: those to remove.
        result: the planner's :class:`tcf.symbolic.PlanResult` (its output, timings per phase).
    """

    plan: list[str] | None
    cost: float | None
    status: str
    planner: str
    seconds: float
    objects: list[str]
    goal: list[str]
    result: PlanResult = field(repr=False)

    @property
    def solved(self) -> bool:
        """True when a plan was found."""
        return self.plan is not None


@dataclass(frozen=True)
class Episode:
    """How :func:`run_episode` ended (its ``summary.json``; the metrics are the README's).

    Attributes:
        cleared: no object left on the table (ground truth) at the end.
        stop_reason: ``table_clear``, ``step_limit``, ``no_feasible_action``, ``time_limit``, ...
        objects_initial: objects of the scene; objects_removed: of them in the bin at the end.
        objects_lost: scene names of the objects that left the table without reaching the bin.
        objects_left: scene names of those still on the table.
        iterations: iterations run; actions: executed actions by kind (``grasp``, ``push``...).
        metrics: ``completion``, ``action_efficiency``, ``grasp_success_rate``, ... (``summary.json``).
        labels: scene name -> the perceived labels that were it, one list per iteration
            (``{"obj1": [["o0"], ["o1"], []]}``: ``[]`` unseen or gone; two labels: cut in two).
        seconds: wall-clock s of the episode; sim_time: simulated s.
        run_dir: the folder with ``summary.json``, ``trace.json``, ``iter_NN.png``, ``config.yaml``.
        summary: the full :class:`tcf.evaluation.episode.EpisodeSummary`.
    """

    cleared: bool
    stop_reason: str
    objects_initial: int
    objects_removed: int
    objects_lost: list[str]
    objects_left: list[str]
    iterations: int
    actions: dict[str, int]
    metrics: dict[str, Any]
    labels: dict[str, list[list[str]]]
    seconds: float
    sim_time: float
    run_dir: Path
    summary: EpisodeSummary = field(repr=False)


# --- the calls ------------------------------------------------------------------------------
def perceive(source: str | Path | PointCloud | Capture | None = None, overrides: Sequence[str] = (),
             **options: Any) -> Perception:
    """Perceive one cloud: the table, the objects (boxes) and the symbolic state; nothing is written.

    Args:
        source: a cloud file (``.pcd``/``.ply``/``.xyz``/``.npz``: ``input.file``; its frame is
            ``input.frame``, default ``world``), a :class:`tcf.cloud.PointCloud`, a sensor's
            :class:`tcf.interfaces.sensor.Capture`, or None: capture the configured simulated
            scene (``scene=``, ``sensor=``, ``robot=``), whose ground truth names the objects.
        overrides, **options: ``tcf-perceive``'s overrides (``segmenter=``, ``perception.*``,
            ``input.*`` for an RGB-D pair or a crop, ``seed=``...).

    Raises:
        TcfError: a bad override, an unreadable file (:class:`tcf.errors.InputFileError`), a
            cloud with no table (the perception errors); ``one_line()`` names the fix.
    """
    from tcf.cloud import PointCloud
    from tcf.interfaces.sensor import Capture
    from tcf.pipeline import build, make_world, perceive_state
    from tcf.registry import BuildContext

    t0 = time.perf_counter()
    texts = override_texts(overrides, options)
    if isinstance(source, (str, Path)):
        texts.insert(0, f"input.file={_value_text(str(source))}")
    elif source is not None and not isinstance(source, (PointCloud, Capture)):
        raise ConfigError(f"tcf.perceive cannot read a {type(source).__name__}",
                          "give a cloud file path, a tcf.cloud.PointCloud, a Capture, or None for a simulated capture")
    cfg = compose("perceive", texts)
    ctx = BuildContext(seed=int(cfg.seed))
    robot_gripper, names = None, None
    if isinstance(source, Capture):
        cloud, info = source.cloud, {"capture": type(source).__name__, "frame": source.cloud.frame}
    elif isinstance(source, PointCloud):
        cloud, info = source, {"cloud": f"{len(source)} points", "frame": source.frame}
    elif source is not None or any(cfg.input.get(k) for k in ("file", "depth", "color", "intrinsics")):
        cloud, info = _read_input(cfg)
    else:
        from tcf.evaluation.matching import label_map

        world = make_world(cfg)
        try:
            capture = world.sensor.capture(world.robot)
            cloud, robot_gripper = capture.cloud, world.robot.arm.gripper
            seen = perceive_state(cloud, build("segmenter", cfg, ctx), build("collision", cfg, ctx), cfg, robot_gripper)
            names = label_map(world.robot, seen.perception.objects)
        finally:
            world.close()
        info = {"scene": world.scene.name, "sensor": cfg.sensor.name, "robot": cfg.robot.name, "frame": cloud.frame}
        return _perception(seen, names, info, t0)
    seen = perceive_state(cloud, build("segmenter", cfg, ctx), build("collision", cfg, ctx), cfg, robot_gripper)
    return _perception(seen, names, info, t0)


def _read_input(cfg: DictConfig) -> tuple[PointCloud, dict[str, Any]]:
    """``cfg.input``'s cloud, moved into ``world`` by ``input.extrinsics`` as ``tcf-perceive`` does."""
    from tcf.cli.perceive import parse_extrinsics
    from tcf.perception.inputs import load_input

    cloud, info = load_input(cfg.input)
    if cfg.input.extrinsics is not None:
        if cloud.frame != "camera":
            raise ConfigError(
                f"input.extrinsics is given but input.frame is {cloud.frame!r}: the cloud would not be moved",
                "add input.frame=camera when the file's points are in the sensor frame, or drop input.extrinsics")
        camera_in_world = parse_extrinsics(cfg.input.extrinsics)
        cloud = cloud.transformed(camera_in_world)
        info["extrinsics"] = camera_in_world.to_dict()
        info["frame"] = cloud.frame
    return cloud, info


def _perception(seen: SceneState, names: Mapping[str, str | None] | None, info: dict[str, Any], t0: float) -> Perception:
    from tcf.symbolic import format_fact

    perception, state = seen.perception, seen.state
    plane = perception.plane
    keys = sorted(state.push_lengths) if state is not None else []
    return Perception(
        objects=[PerceivedObject.of(o, (names or {}).get(o.name)) for o in perception.objects],
        facts=sorted(format_fact(f) for f in state.state.facts) if state is not None else [],
        push_lengths={f"{o} {d}": float(state.push_lengths[(o, d)]) for o, d in keys},
        push_costs={f"{o} {d}": int(state.push_costs[(o, d)]) for o, d in keys},
        plane=tuple(float(v) for v in plane.coefficients),
        frame=str(plane.frame), table_points=int((perception.labels == 0).sum()),
        warnings=[w["code"] for w in perception.tabletop.warnings], source=info,
        seconds=time.perf_counter() - t0,
        state=state.state if state is not None and perception.objects else None, result=seen,
    )


def plan(state: Perception | SymbolicState | str | Path, planner: str = "native", overrides: Sequence[str] = (),
         workdir: str | Path | None = None, **options: Any) -> PlanAnswer:
    """Plan the pushes and grasps that clear ``state`` (Sec. 3.4), checked against the domain.

    Args:
        state: a :class:`Perception` (its state), a :class:`tcf.symbolic.SymbolicState`, or the
            path of a state file (``tcf-plan state=FILE``'s format, ``tcf/planning/state.py``).
        planner: the planner backend (``native``, ``fast_downward``, ``unified_planning``; ``tcf-plugins``).
        overrides, **options: ``tcf-plan``'s overrides (``planner.time_limit=5``...).
        workdir: folder for the planner's files (``domain.pddl``, ``problem.pddl``, ``planner.log``);
            None: none kept.

    Raises:
        TcfError: a bad state or state file, an unknown planner or key, a planner error
            (:class:`tcf.planning.errors.PlannerFailedError`), or a plan the domain does not allow.
    """
    from tcf.planning.errors import InvalidPlanError, PlannerFailedError
    from tcf.planning.semantics import validate_plan
    from tcf.planning.state import load_state
    from tcf.registry import BuildContext, get_registry

    if isinstance(state, Perception):
        if state.state is None:
            raise ConfigError("the perception found no object: there is nothing to plan",
                              "perceive a table with objects on it (Perception.count > 0)")
        symbolic = state.state
    elif isinstance(state, (str, Path)):
        symbolic = load_state(Path(state))
    else:
        symbolic = state
    cfg = compose("plan", [f"planner={planner}", "state=api", *override_texts(overrides, options)])
    folder = Path(workdir) if workdir is not None else None
    if folder is not None:
        folder.mkdir(parents=True, exist_ok=True)
    backend = get_registry().create("planner", cfg.planner, BuildContext(seed=int(cfg.seed), run_dir=folder))
    result = backend.plan(symbolic, workdir=folder)
    if result.status == "error":
        first = next((line for line in result.output.splitlines() if line.strip()), "no output")
        raise PlannerFailedError(f"planner {result.planner} failed: {first}",
                                 "pass workdir=DIR to keep the planner's files and read its planner.log")
    cost = result.cost
    if result.plan is not None:
        checked = validate_plan(symbolic, result.plan)
        if cost is not None and abs(checked - cost) > 1e-6:
            raise InvalidPlanError(f"planner {result.planner} reports cost {cost:g}, the plan costs {checked}",
                                   "the planner's cost model differs from Sec. 3.4.3; report this as a bug")
        cost = checked
    return PlanAnswer(plan=result.plan, cost=cost, status=result.status, planner=str(cfg.planner.name),
                      seconds=float(result.time), objects=list(symbolic.objects),
                      goal=list(symbolic.goal_objects), result=result)


def _fresh_run_dir() -> Path:
    """``outputs/YYYY-MM-DD/HH-MM-SS`` under the working directory (``-1``, ``-2``... when taken), as ``tcf``."""
    now = datetime.now()
    base = Path("outputs") / f"{now:%Y-%m-%d}" / f"{now:%H-%M-%S}"
    folder, k = base, 0
    while folder.exists():
        k += 1
        folder = base.with_name(f"{base.name}-{k}")
    return folder


def run_episode(overrides: Sequence[str] = (), run_dir: str | Path | None = None, **options: Any) -> Episode:
    """Clear the configured table (thesis Alg. 1), as ``tcf`` does: the same outputs in ``run_dir``.

    Args:
        overrides, **options: ``tcf``'s overrides (``scene=clutter``, ``scene.num_objects=3``,
            ``seed=5``, ``planner=``, ``strategy=``, ``loop.max_iterations=``...).
        run_dir: the output folder (must hold no other run); None: a new
            ``outputs/YYYY-MM-DD/HH-MM-SS`` under the working directory.

    Raises:
        TcfError: a bad override, a run folder that holds another run, or the error that ended
            the episode (its ``summary.json`` and ``trace.json`` are written first).
    """
    from tcf.cli.run import run_episode_recorded
    from tcf.rundir import claim_run_dir

    cfg = compose("config", overrides, **options)
    folder = Path(run_dir) if run_dir is not None else _fresh_run_dir()
    claim_run_dir(folder, exclusive=True, key="run_dir")
    t0 = time.perf_counter()
    summary = run_episode_recorded(cfg, folder)
    return Episode(
        cleared=bool(summary.cleared), stop_reason=summary.stop_reason, objects_initial=summary.objects_initial,
        objects_removed=summary.objects_removed, objects_lost=list(summary.objects_lost),
        objects_left=list(summary.objects_left), iterations=summary.iterations, actions=dict(summary.actions),
        metrics=summary.metrics(), labels={k: [list(x) for x in v] for k, v in getattr(summary, "labels", {}).items()},
        seconds=time.perf_counter() - t0, sim_time=float(summary.sim_time), run_dir=folder.resolve(), summary=summary,
    )

