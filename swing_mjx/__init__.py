"""swing_mjx: the 3D golf downswing of MacKenzie & Sprigings (2009) as a batched MJX optimiser.

Importing the package imports MuJoCo MJX once with its optional-backend notices ("Failed to import
warp", printed on stdout when NVIDIA Warp is not installed: not an error of ours) dropped, so that
stdout carries only what a command prints and a one-line error is one line. Anything else the
import prints goes to stderr.
"""

import contextlib as _contextlib
import io as _io
import sys as _sys

_NOTICES = ("Failed to import warp", "Failed to import mujoco_warp")

with _contextlib.redirect_stdout(_io.StringIO()) as _out:
    import mujoco.mjx  # noqa: F401
for _line in _out.getvalue().splitlines():
    if not _line.startswith(_NOTICES):
        print(_line, file=_sys.stderr)
