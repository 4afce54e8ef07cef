"""A golfer's measured 2D kinematics: reading, filtering and polynomial fitting (paper sec. 2.1, 2.5).

The CSV holds time and the three absolute 2D angles (torso, lead arm, club) as the paper's camera
saw them, from the top of the backswing to impact. Its header names the columns with units:
`time (s), torso (deg), arm (deg), club (deg)`. Each angle is low-pass filtered (Butterworth,
fourth order overall: a second-order filter run forward and backward, which also removes the phase
lag) at a cutoff chosen for it by residual analysis, as the paper chose each of its cutoffs "based
on their residual plots" (`residual_cutoff`), or at one given cutoff; the downswing starts at the
first torso rotation toward the target, and each curve is fitted by a polynomial (6th degree, as
the paper) in downswing time, whose R^2 is reported.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.signal import butter, filtfilt

from .. import config

HEADER = ("time (s)", "torso (deg)", "arm (deg)", "club (deg)")
# a downswing turns the torso, arm and club through tens to hundreds of degrees; a file whose every
# angle spans less than 2 pi holds radians
RADIAN_SPAN = 2 * math.pi


class KinematicsError(config.OneLineError):
    """A malformed golfer file; the message is one line saying what and where."""


@dataclass(frozen=True)
class GolferFit:
    t: np.ndarray  # downswing time of each sample (s)
    angles: np.ndarray  # (n, 3) filtered angles (deg)
    raw: np.ndarray  # (n, 3) raw angles (deg)
    coef: np.ndarray  # (3, degree + 1), highest power first
    r2: np.ndarray  # (3,)
    t_end: float
    cutoff_hz: np.ndarray  # (3,) each angle's filter cutoff
    noise_deg: np.ndarray  # (3,) the residual analysis's noise estimate (nan at a given cutoff)
    # time 0 is the first torso rotation toward the target (else the file's first sample)
    from_torso: bool = True


def _norm(h: str) -> str:
    return " ".join(h.strip().lower().split())


def read_csv(path: str | Path) -> tuple[np.ndarray, np.ndarray]:
    """Time (s) and angles (n, 3) in degrees; raises KinematicsError naming the file and line."""
    p = Path(path)
    try:
        text = p.read_text()
    except OSError as e:
        raise KinematicsError(f"golfer file '{p}': cannot read ({e.strerror})") from None
    rows = [
        (n, r)
        for n, r in enumerate(csv.reader(text.splitlines()), start=1)
        if r and not r[0].lstrip().startswith("#")
    ]
    if not rows:
        raise KinematicsError(f"golfer file '{p}': empty")
    n_head, head_row = rows[0]
    if tuple(_norm(h) for h in head_row) != HEADER:
        raise KinematicsError(
            f"golfer file '{p}' line {n_head}: header must be '{', '.join(HEADER)}' "
            f"(got '{', '.join(head_row)}')"
        )
    data, lines = [], []
    for i, r in rows[1:]:
        if len(r) != 4:
            raise KinematicsError(f"golfer file '{p}' line {i}: expected 4 values, got {len(r)}")
        try:
            vals = [float(x) for x in r]
        except ValueError:
            raise KinematicsError(f"golfer file '{p}' line {i}: not a number in {r!r}") from None
        if not all(math.isfinite(v) for v in vals):
            raise KinematicsError(f"golfer file '{p}' line {i}: non-finite value in {r!r}")
        data.append(vals)
        lines.append(i)
    if len(data) < 20:
        raise KinematicsError(f"golfer file '{p}': need at least 20 samples (got {len(data)})")
    a = np.asarray(data)
    if np.any(np.diff(a[:, 0]) <= 0):
        i = lines[int(np.argmax(np.diff(a[:, 0]) <= 0)) + 1]
        raise KinematicsError(f"golfer file '{p}' line {i}: time must increase")
    span = np.ptp(a[:, 1:], axis=0)
    if np.all(span < RADIAN_SPAN):
        raise KinematicsError(
            f"golfer file '{p}': every angle spans under {RADIAN_SPAN:.2f} over the file "
            f"(torso {span[0]:.2f}, arm {span[1]:.2f}, club {span[2]:.2f}): radians under a (deg) header? "
            "convert to degrees"
        )
    return a[:, 0], a[:, 1:]


def downswing_start(torso_deg: np.ndarray) -> int:
    """The sample where the downswing starts (paper sec. 2.5): the last one before the torso's angle
    first rises, i.e. first turns toward the target; 0 if it never does. The model's stream applies
    the same rule to its own angle (simulate.accumulate), so model and golfer share time 0."""
    rising = np.mod(np.diff(torso_deg) + 180.0, 360.0) - 180.0 > 0
    return int(np.argmax(rising)) if np.any(rising) else 0


def lowpass(x: np.ndarray, cutoff_hz: float, fs: float) -> np.ndarray:
    """`x` filtered by a second-order Butterworth run forward and backward (fourth order, no lag)."""
    b, a = butter(2, cutoff_hz / (fs / 2))
    return filtfilt(b, a, x, padlen=len(x) - 1)  # a long odd extension: small end transients


RESIDUAL_STEP_HZ = 0.5
RESIDUAL_TOP = 0.1  # of the sampling rate: the cutoffs tried run from 1 Hz to fs / 10


def residual_cutoff(x: np.ndarray, fs: float) -> tuple[float, float]:
    """Winter's residual analysis (Biomechanics and Motor Control of Human Movement, 1990, pp.
    41-43): the RMS residual between `x` and `x` filtered at each cutoff from 1 Hz to fs / 10, in
    0.5 Hz steps; a line through the upper half of them, where only noise is left to remove, meets
    0 Hz at the noise's RMS; the cutoff is the lowest whose residual is down to it. Returns (cutoff
    in Hz, noise estimate in x's unit). The choice moves with the range tried (by up to 5 Hz on the
    example golfer's club between fs / 10 and fs / 4), so the range is fixed."""
    cutoffs = np.arange(1.0, RESIDUAL_TOP * fs + 1e-9, RESIDUAL_STEP_HZ)
    residual = np.array([np.sqrt(np.mean((x - lowpass(x, fc, fs)) ** 2)) for fc in cutoffs])
    noisy = cutoffs >= cutoffs[-1] / 2
    _, noise = np.polyfit(cutoffs[noisy], residual[noisy], 1)
    down = residual <= noise
    return float(cutoffs[int(np.argmax(down))] if down.any() else cutoffs[-1]), float(noise)


def fit(times: np.ndarray, ang: np.ndarray, cutoff_hz: float, degree: int, start: str = "torso") -> GolferFit:
    """Filter, find the downswing start and fit each angle by a polynomial in downswing time.

    `cutoff_hz` 0: each angle's cutoff by residual analysis (`residual_cutoff`, the paper's way);
    else that cutoff for all three. `start="torso"`: the downswing starts at the first torso
    rotation toward the target (the paper); `start="file"`: at the file's first sample."""
    fs = 1.0 / np.median(np.diff(times))
    if not cutoff_hz < fs / 2:
        raise KinematicsError(
            f"config key 'golfer.cutoff_hz' ({cutoff_hz:g} Hz) must be below the samples' Nyquist frequency "
            f"({fs / 2:.3g} Hz)"
        )
    if cutoff_hz == 0 and RESIDUAL_TOP * fs < 2.0:
        raise KinematicsError(
            f"samples at {fs:.3g} Hz are too slow for the residual analysis (at least 20 Hz): "
            "set config key 'golfer.cutoff_hz'"
        )
    chosen = [residual_cutoff(ang[:, k], fs) if cutoff_hz == 0 else (cutoff_hz, np.nan) for k in range(3)]
    filt = np.column_stack([lowpass(ang[:, k], chosen[k][0], fs) for k in range(3)])
    i0 = downswing_start(filt[:, 0]) if start == "torso" else 0
    tt = times[i0:] - times[i0]
    coef = np.zeros((3, degree + 1))
    r2 = np.zeros(3)
    for k in range(3):
        y = filt[i0:, k]
        coef[k] = np.polyfit(tt, y, degree)
        res = y - np.polyval(coef[k], tt)
        r2[k] = 1.0 - np.sum(res**2) / np.sum((y - y.mean()) ** 2)
    return GolferFit(
        t=tt,
        angles=filt[i0:],
        raw=ang[i0:],
        coef=coef,
        r2=r2,
        t_end=float(tt[-1]),
        cutoff_hz=np.array([c for c, _ in chosen]),
        noise_deg=np.array([n for _, n in chosen]),
        from_torso=start == "torso",
    )


MAX_SPAN_S = 10.0  # a downswing file spans well under a second or two


def load(path: str | Path, cutoff_hz: float, degree: int, start: str = "torso") -> GolferFit:
    t, ang = read_csv(path)
    span = float(t[-1] - t[0])
    if span > MAX_SPAN_S:
        raise KinematicsError(
            f"golfer file '{path}': its times span {span:g} s, not a downswing: the time column is in "
            "seconds (were these milliseconds?)"
        )
    try:
        return fit(t, ang, cutoff_hz, degree, start)
    except KinematicsError as e:
        raise KinematicsError(f"golfer file '{path}': {e}") from None


def from_config(golfer_cfg: config.Golfer) -> GolferFit:
    """The config's golfer (`[golfer]`), fitted; ConfigError if none is named, and a bad file's
    KinematicsError led by the key that named it."""
    if not golfer_cfg.csv:
        raise config.ConfigError("config key 'golfer.csv': the validation run needs a golfer file (got '')")
    try:
        return load(golfer_cfg.csv, golfer_cfg.cutoff_hz, golfer_cfg.poly_degree, golfer_cfg.start)
    except KinematicsError as e:  # the key that named the file, so a user knows what to change
        raise KinematicsError(f"config key 'golfer.csv': {e}") from None


def write_csv(path: str | Path, times: np.ndarray, ang: np.ndarray, comment: str = "") -> None:
    lines = [f"# {c}" for c in comment.splitlines()] + [", ".join(HEADER)]
    lines += [f"{a:.4f}, {b:.4f}, {c:.4f}, {d:.4f}" for a, (b, c, d) in zip(times, ang)]
    Path(path).write_text("\n".join(lines) + "\n")
