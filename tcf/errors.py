"""Typed errors of tcf.

Every error a user can cause is a :class:`TcfError`: its message names the problem and
its ``fix`` says what to do. The CLI prints ``tcf: error: <message> (fix: <fix>)`` as one
line and exits non-zero; library users catch the type they care about.
"""

from __future__ import annotations


class TcfError(Exception):
    """Base of every tcf error: a problem a user can act on."""

    exit_code: int = 2

    def __init__(self, message: str, fix: str | None = None) -> None:
        super().__init__(message)
        self.message = message
        self.fix = fix

    def one_line(self) -> str:
        """The message and the fix as one line, as the CLI prints it."""
        text = " ".join(self.message.split())
        if self.fix:
            text += f" (fix: {' '.join(self.fix.split())})"
        return text

    def __str__(self) -> str:
        return self.one_line()


class ConfigError(TcfError):
    """A configuration value or key is wrong (unknown key, bad type, bad value)."""


class PluginError(TcfError):
    """A plugin cannot be found, loaded or instantiated."""


class PluginNotFoundError(PluginError):
    """No plugin of that kind has that name."""


class PluginUnavailableError(PluginError):
    """The plugin is registered but its dependencies do not import here."""


class SceneError(TcfError):
    """A scene file or scene specification is missing, unreadable or invalid."""


class SensorError(TcfError):
    """A depth sensor could not produce a capture."""


class RobotError(TcfError):
    """The robot backend failed (simulation, execution, rendering)."""


class CollisionError(TcfError):
    """A collision query cannot be answered (e.g. unusable vertices for a convex shape)."""


class InputFileError(TcfError):
    """A user-given file is missing, unreadable or malformed."""


class PhysicsError(RobotError):
    """The simulation left the physically possible: a non-finite pose, or a body thrown out of the workspace."""


class TimeLimitError(TcfError):
    """A call (planner, IK, OMPL, rendering) or an episode ran past its configured time limit.

    ``what`` names the call, ``limit`` is the limit (s), ``key`` the config key that sets it,
    ``elapsed`` the wall-clock seconds it had run when stopped (None when unknown). The message
    names all of them and the fix says how to raise the limit.
    """

    exit_code = 1

    def __init__(self, what: str, limit: float, key: str, elapsed: float | None = None) -> None:
        ran = f", stopped after {elapsed:.3g} s" if elapsed is not None else ""
        super().__init__(
            f"{what} exceeded its time limit of {limit:g} s ({key}{ran})",
            f"raise {key} (e.g. {key}={max(2 * limit, 1):g}) or find what makes it slow",
        )
        self.what, self.limit, self.key, self.elapsed = what, float(limit), key, elapsed

    def __reduce__(self):  # type: ignore[no-untyped-def]
        # Launchers (joblib, Ray, submitit) pickle a failed job's exception: keep the fields.
        return (type(self), (self.what, self.limit, self.key, self.elapsed))
