"""The arm's kinematics in pinocchio and a damped least-squares IK solver.

Frames and units: ``world`` is the URDF root (the robot base frame, as the robot backend
loads the arm at the origin); joint values are radians in ``ArmModel.joint_names`` order;
the tool frame is ``ee_link`` composed with ``ArmModel.tool_offset`` (origin at the fingers'
closing point, z the approach direction). Positions are metres.

The URDF is the one the robot backend loaded (``ArmModel.urdf_path``). Joints that are not
arm joints (the fingers) are locked, so the reduced model has exactly the arm's joints.

IK (``solve``): the error is ``log6(oMtool^-1 oMtarget)``, a twist in the LOCAL tool frame,
with the matching LOCAL frame Jacobian mapped through ``Jlog6`` (pinocchio's reference
scheme), step ``dq = -J^T (J J^T + damping I)^-1 e``, clamped to ``max_step`` and to the joint
limits (less ``joint_limit_margin``). A joint that a step would push through its limit is
frozen for that step (its Jacobian column zeroed), so the others compensate instead of the
whole step being clipped away. A waypoint is reached when the tool origin is within
``tolerance_position`` and the rotation angle within ``tolerance_rotation``.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from tcf.errors import PluginError
from tcf.interfaces.robot import ArmModel
from tcf.pose import Pose

TOOL_FRAME = "tcf_tool"


class IkTimeout(Exception):
    """The time budget of a check ran out while solving (internal: turned into a result)."""


@dataclass
class IkSolution:
    """The outcome of solving one tool pose.

    Attributes:
        q: best configuration found (rad, arm joint order), always within the joint limits.
        success: both tolerances met.
        position_error: tool-origin distance to the target at ``q`` (m).
        rotation_error: rotation angle between the tool frame and the target at ``q`` (rad).
        iterations: DLS iterations over all attempts.
        attempts: 1 when solved from the seed, 1 + k when the k-th random restart was used
            (or the number tried when it failed).
        at_limits: arm joints within 1e-6 rad of their (margin-reduced) limit at ``q``.
    """

    q: np.ndarray
    success: bool
    position_error: float
    rotation_error: float
    iterations: int
    attempts: int
    at_limits: list[str] = field(default_factory=list)


def _pin() -> Any:
    import pinocchio

    return pinocchio


class ArmKinematics:
    """The arm of an :class:`ArmModel` as a reduced pinocchio model with a tool frame.

    Attributes:
        arm: the robot backend's arm model.
        model, data: the reduced pinocchio model (arm joints only) and its data.
        geometry: the reduced collision ``GeometryModel`` (``with_geometry=True``), else None.
        tool_frame: the frame id of the tool frame in ``model``.
        lower, upper: the arm's joint limits (rad), from the ArmModel (what the backend enforces).
        finger_values: the locked values (m or rad) of the non-arm joints, by joint name.
    """

    def __init__(self, arm: ArmModel, with_geometry: bool = False, finger_width: float | None = None) -> None:
        pin = _pin()
        self.arm = arm
        path = arm.urdf_path
        try:
            full = pin.buildModelFromUrdf(path)
        except (RuntimeError, ValueError) as exc:
            raise PluginError(
                f"reachability: pinocchio cannot load the arm's URDF {path!r}: {exc}",
                "check the robot backend's urdf setting (arm.urdf_path must be a readable URDF file)",
            ) from exc
        missing = [n for n in arm.joint_names if not full.existJointName(n)]
        if missing:
            raise PluginError(
                f"reachability: URDF {path!r} has no joint(s) {', '.join(missing)} of the arm model",
                "the robot backend's ArmModel.joint_names must name joints of its URDF",
            )
        if not full.existFrame(arm.ee_link):
            raise PluginError(f"reachability: URDF {path!r} has no link {arm.ee_link!r} (ArmModel.ee_link)")

        # Lock every other joint (the fingers) at the gripper's opening: it matters only for
        # collisions, the tool frame hangs on the hand.
        width = arm.gripper.opening_width if finger_width is None else float(finger_width)
        q_ref = pin.neutral(full)
        lock: list[int] = []
        self.finger_values: dict[str, float] = {}
        for jid in range(1, full.njoints):
            name = full.names[jid]
            if name in arm.joint_names:
                continue
            lock.append(jid)
            j = full.joints[jid]
            if j.nq == 1:
                lo, hi = full.lowerPositionLimit[j.idx_q], full.upperPositionLimit[j.idx_q]
                q_ref[j.idx_q] = float(np.clip(width / 2.0, lo, hi))
                self.finger_values[name] = float(q_ref[j.idx_q])
        self.geometry = None
        if with_geometry:
            import os

            try:
                geom = pin.buildGeomFromUrdf(
                    full, path, pin.GeometryType.COLLISION, package_dirs=[os.path.dirname(path)]
                )
            except (RuntimeError, ValueError) as exc:
                raise PluginError(
                    f"reachability: pinocchio cannot load the collision meshes of {path!r}: {exc}",
                    "the URDF's collision meshes must be files next to it (package:// resolves to its folder)",
                ) from exc
            model, self.geometry = pin.buildReducedModel(full, geom, lock, q_ref)
        else:
            model = pin.buildReducedModel(full, lock, q_ref)

        bad = [model.names[j] for j in range(1, model.njoints) if model.joints[j].nq != 1 or model.joints[j].nv != 1]
        if bad:
            raise PluginError(
                f"reachability: joints {', '.join(bad)} of {path!r} are not 1-DoF revolute/prismatic joints",
                "the DLS solver handles 1-DoF joints only",
            )
        # Map arm-order vectors to pinocchio's q/v order (the same for a serial chain).
        self._iq = np.array([model.joints[model.getJointId(n)].idx_q for n in arm.joint_names])
        self._iv = np.array([model.joints[model.getJointId(n)].idx_v for n in arm.joint_names])
        self.nq = int(model.nq)

        ee = model.getFrameId(arm.ee_link)
        parent = model.frames[ee]
        offset = pin.SE3(np.asarray(arm.tool_offset.rotation, float), np.asarray(arm.tool_offset.translation, float))
        self.tool_frame = model.addFrame(
            pin.Frame(TOOL_FRAME, parent.parentJoint, ee, parent.placement * offset, pin.FrameType.OP_FRAME)
        )
        self.model = model
        self.data = model.createData()
        self.lower = np.asarray(arm.lower, float).copy()
        self.upper = np.asarray(arm.upper, float).copy()
        if self.lower.shape != (len(arm.joint_names),) or self.upper.shape != self.lower.shape:
            raise PluginError(
                f"reachability: ArmModel limits have shapes {self.lower.shape} / {self.upper.shape} "
                f"for {len(arm.joint_names)} joints"
            )

    # conversions ---------------------------------------------------------------------
    def to_pin(self, q: np.ndarray) -> np.ndarray:
        """Arm-order joint values (rad) -> pinocchio configuration vector."""
        out = np.zeros(self.nq)
        out[self._iq] = q
        return out

    def fk(self, q: np.ndarray) -> Pose:
        """Tool pose (``world`` <- ``tool``) at arm joints ``q`` (rad)."""
        pin = _pin()
        pin.framesForwardKinematics(self.model, self.data, self.to_pin(np.asarray(q, float)))
        m = self.data.oMf[self.tool_frame]
        return Pose(m.rotation.copy(), m.translation.copy(), "world", "tool")

    # IK ------------------------------------------------------------------------------
    def solve(
        self,
        target: Pose,
        seed: np.ndarray,
        cfg: Any,
        rng: np.random.Generator,
        deadline: float = float("inf"),
    ) -> IkSolution:
        """Joints (rad) that put the tool frame at ``target`` (``world`` <- tool).

        The first attempt starts at ``seed`` (clipped into the limits); then up to
        ``cfg.restarts`` attempts start at configurations drawn uniformly within the limits
        from ``rng``. Returns the first converged attempt, or the best one (smallest error
        relative to the tolerances). Raises :class:`IkTimeout` once ``time.perf_counter()``
        passes ``deadline``.
        """
        pin = _pin()
        lo = self.lower + cfg.joint_limit_margin
        hi = self.upper - cfg.joint_limit_margin
        if np.any(lo > hi):
            raise PluginError(
                f"reachability: joint_limit_margin {cfg.joint_limit_margin} rad is larger than half a joint range"
            )
        o_m_des = pin.SE3(np.asarray(target.rotation, float), np.asarray(target.translation, float))
        best: IkSolution | None = None
        best_score = float("inf")
        iterations = 0
        for attempt in range(cfg.restarts + 1):
            start = np.clip(np.asarray(seed, float), lo, hi) if attempt == 0 else rng.uniform(lo, hi)
            q, pos_err, rot_err, n = self._dls(o_m_des, start, lo, hi, cfg, deadline)
            iterations += n
            ok = pos_err <= cfg.tolerance_position and rot_err <= cfg.tolerance_rotation
            score = pos_err / cfg.tolerance_position + rot_err / cfg.tolerance_rotation
            if ok or score < best_score:
                at = (q <= lo + 1e-6) | (q >= hi - 1e-6)
                names = [self.arm.joint_names[i] for i in np.flatnonzero(at)]
                best = IkSolution(q, ok, pos_err, rot_err, iterations, attempt + 1, names)
                best_score = score
            if ok:
                break
        assert best is not None
        best.iterations = iterations
        if not best.success:
            best.attempts = cfg.restarts + 1
        return best

    def _dls(
        self, o_m_des: Any, q: np.ndarray, lo: np.ndarray, hi: np.ndarray, cfg: Any, deadline: float
    ) -> tuple[np.ndarray, float, float, int]:
        """One DLS attempt from ``q``: (joints, position error m, rotation error rad, iterations)."""
        pin = _pin()
        model, data, fid = self.model, self.data, self.tool_frame
        iq, iv = self._iq, self._iv
        qp = self.to_pin(q)
        window_err = float("inf")
        pos_err = rot_err = float("inf")
        k = 0
        for k in range(cfg.max_iterations + 1):
            if time.perf_counter() > deadline:
                raise IkTimeout
            # One forward pass gives the joint placements and Jacobians (computeFrameJacobian
            # would not update data.oMi); the tool frame's placement and Jacobian follow.
            pin.computeJointJacobians(model, data, qp)
            i_m_d = pin.updateFramePlacement(model, data, fid).actInv(o_m_des)
            jac = pin.getFrameJacobian(model, data, fid, pin.LOCAL)[:, iv]
            err = pin.log6(i_m_d).vector
            pos_err = _norm((o_m_des.translation - data.oMf[fid].translation).tolist())
            rot_err = _norm(err[3:].tolist())  # the angle of the relative rotation
            if (pos_err <= cfg.tolerance_position and rot_err <= cfg.tolerance_rotation) or k == cfg.max_iterations:
                break
            if k % cfg.stall_iterations == 0:
                norm = _norm(err.tolist())
                if norm > 0.99 * window_err:
                    break  # a local minimum or a limit: a restart is the better use of the time
                window_err = norm
            jac = -_matmul(pin.Jlog6(i_m_d.inverse()), jac)  # fixed-order products (see _matmul)
            qa = qp[iq]
            dq = self._step(jac, err, cfg)
            # Freeze the joints this step would push through a limit, and solve again.
            blocked = ((qa + dq < lo) & (dq < 0)) | ((qa + dq > hi) & (dq > 0))
            if blocked.any() and not blocked.all():
                jac[:, blocked] = 0.0
                dq = self._step(jac, err, cfg)
                dq[blocked] = 0.0
            qp[iq] = np.clip(qa + dq, lo, hi)
        return qp[iq].copy(), pos_err, rot_err, k

    @staticmethod
    def _step(jac: np.ndarray, err: np.ndarray, cfg: Any) -> np.ndarray:
        """Damped least-squares step ``-J^T (J J^T + damping I)^-1 err`` for ``err`` (6,), clamped to
        ``max_step`` (rad), in a fixed order of IEEE operations (see :func:`_matmul`)."""
        j = jac.tolist()
        rows = len(j)
        a = [[_dot(j[r], j[c]) + (cfg.damping if r == c else 0.0) for c in range(rows)] for r in range(rows)]
        y = _solve_spd(a, [float(e) for e in err])
        dq = np.array([-_dot([j[r][c] for r in range(rows)], y) for c in range(len(j[0]))])
        peak = float(np.abs(dq).max())
        if peak > cfg.max_step:
            dq *= cfg.max_step / peak
        return dq


# Fixed-order linear algebra for the DLS step. numpy's ``@`` and ``linalg.solve`` call OpenBLAS,
# which picks its kernels by CPU at run time (SkylakeX, Zen, Haswell, Sandybridge, ...); their
# different summation orders change the IK solution in the last bits, the simulated motion
# follows those joints, and the chaotic physics turned that into a different episode: the
# default scene's run seed 4 ends no_feasible_action with OPENBLAS_CORETYPE native or Haswell
# and clears the table with Sandybridge, same packages, same machine. Plain Python floats in a
# fixed order give the same bits on every x86-64 CPU. The matrices are 6x6 and 6x7.


def _dot(a: list[float], b: list[float]) -> float:
    """sum(a[i] * b[i]) left to right (Python floats: IEEE double, no FMA, no reordering)."""
    total = 0.0
    for x, y in zip(a, b):
        total += x * y
    return total


def _norm(a: list[float]) -> float:
    """The Euclidean norm by :func:`_dot` (np.linalg.norm calls BLAS)."""
    return math.sqrt(_dot(a, a))


def _matmul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``a @ b`` for small matrices, each entry a left-to-right :func:`_dot` (no BLAS)."""
    ra, cb = a.tolist(), b.T.tolist()
    return np.array([[_dot(row, col) for col in cb] for row in ra])


def _solve_spd(a: list[list[float]], b: list[float]) -> list[float]:
    """``a x = b`` for a symmetric positive definite ``a`` (J J^T + damping I) by Cholesky, in a fixed order.

    A matrix that is not positive definite (damping 0 at a singularity) falls back to
    ``numpy.linalg.lstsq`` (that case depends on the BLAS kernel again, and is rare).
    """
    n = len(b)
    low = [[0.0] * n for _ in range(n)]
    for i in range(n):
        for k in range(i + 1):
            s = a[i][k]
            for m in range(k):
                s -= low[i][m] * low[k][m]
            if i == k:
                if not s > 0.0:
                    return np.linalg.lstsq(np.array(a), np.array(b), rcond=None)[0].tolist()
                low[i][i] = math.sqrt(s)
            else:
                low[i][k] = s / low[k][k]
    z = [0.0] * n
    for i in range(n):
        s = b[i]
        for m in range(i):
            s -= low[i][m] * z[m]
        z[i] = s / low[i][i]
    x = [0.0] * n
    for i in reversed(range(n)):
        s = z[i]
        for m in range(i + 1, n):
            s -= low[m][i] * x[m]
        x[i] = s / low[i][i]
    return x
