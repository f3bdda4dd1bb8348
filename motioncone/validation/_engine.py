"""The one place that imports MuJoCo, with the message that names the extra."""

from __future__ import annotations

from types import ModuleType

#: What to install when MuJoCo is missing.
INSTALL_HINT = 'pip install "motioncone[mujoco]"'


def load_mujoco() -> ModuleType:
    """The ``mujoco`` module, imported on first use.

    Returns
    -------
    module
        ``mujoco``.

    Raises
    ------
    ImportError
        When MuJoCo is not installed; the message names the extra to install.
    """
    try:
        import mujoco
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError(
            "motioncone.validation needs the MuJoCo physics engine, which is not "
            f"installed: {INSTALL_HINT}"
        ) from exc
    return mujoco
