"""MuJoCo MJX, imported once with its optional-backend notices dropped.

MJX prints "Failed to import warp" on stdout when NVIDIA Warp is not installed: not an error of
ours. Dropping it keeps stdout for what a command prints (one strict JSON object under `--json`)
and a one-line error one line. Anything else the import prints goes to stderr. The package's
modules take `mjx` from here (`from .mjx_import import mjx`), so importing `swing_mjx` itself, or
its command line before the input is checked, loads neither MuJoCo nor JAX.
"""

import contextlib
import io
import sys

NOTICES = ("Failed to import warp", "Failed to import mujoco_warp")

with contextlib.redirect_stdout(io.StringIO()) as _printed:
    from mujoco import mjx
for _line in _printed.getvalue().splitlines():
    if not _line.startswith(NOTICES):
        print(_line, file=sys.stderr)

__all__ = ["mjx"]
