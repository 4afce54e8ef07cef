"""A sweep's results as one tidy table, a row per point, and its figures.

A row holds the point's keys, its group (one compiled search each), the search's best fitness
(`search_best_fitness`, on MJX at the search's step) and how it stopped, the optimum's variables, and every figure of the optimum's report, flattened to columns:
- nested figures get dotted names (`shaft_deflection_cm.toe_at_impact`);
- vectors get x/y/z (`clubhead_velocity_mps.x`, which is Gx);
- each paper check gets its value (`check.gx_mps`) and its pass (`check.gx_mps.pass`);
- `fitness` is the report's: the C engine's, at the report's accuracy.
The columns are the union over the rows, in the order they first appear. A point whose report
lacks a figure (no impact) has an empty cell there.

The figures show Gx, the dynamic loft and the face angle ("dynamic close", closed negative) against
the keys:
- with two or more grid axes, a heat map over the first two, one panel per quantity (further axes
  and point sets get a row of panels each);
- with one axis, lines against it, one per point set.
"""

from __future__ import annotations

import csv
import itertools
import math
from pathlib import Path
from typing import Any

import numpy as np

from ... import rundir
from ...outputs import plots
from . import points as pts

FIGURE_COLUMNS = (
    ("clubhead_velocity_mps.x", "Gx at impact (m/s)"),
    ("dynamic_loft_deg", "dynamic loft (deg)"),
    ("face_angle_deg", "face angle (deg, open +)"),
)
_XYZ = ("x", "y", "z")


def flatten(figures: dict, prefix: str = "") -> dict[str, Any]:
    """A report's figures as {column: scalar}."""
    out: dict[str, Any] = {}
    for k, v in figures.items():
        name = f"{prefix}{k}"
        if k == "checks" and isinstance(v, dict):
            for c, r in v.items():
                out[f"check.{c}"] = r.get("value")
                out[f"check.{c}.pass"] = r.get("pass")
        elif isinstance(v, dict):
            out.update(flatten(v, name + "."))
        elif isinstance(v, (list, tuple)):
            if len(v) == 3 and all(x is None or isinstance(x, (int, float)) for x in v):
                out.update({f"{name}.{a}": x for a, x in zip(_XYZ, v)})
            elif len(v) <= 8 and all(isinstance(x, (int, float, str)) for x in v):
                out.update({f"{name}.{i}": x for i, x in enumerate(v)})
        else:
            out[name] = v
    return out


def row(index: int, group: int, point: dict, result: dict) -> dict[str, Any]:
    """One point's row of sweep.csv (its layout's version first: rundir.SCHEMA_VERSION)."""
    r: dict[str, Any] = {"schema_version": rundir.SCHEMA_VERSION, "point": index, "group": group}
    r.update(pts.values(point))
    r["status"] = result["status"]
    r["search_best_fitness"] = result["fitness"]  # the search's own (MJX); `fitness`: the report's
    r.update({k: result[k] for k in ("generations_run", "stopped")})
    r.update({f"x.{k}": v for k, v in result["variables"].items()})
    r.update(flatten(result["report"]))
    return r


def columns(rows: list[dict]) -> list[str]:
    cols: dict[str, None] = {}
    for r in rows:
        cols.update(dict.fromkeys(r))
    return list(cols)


def _cell(v: Any) -> str:
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    return f"{v:.6g}" if isinstance(v, float) else str(v)


def write_csv(path: Path, rows: list[dict]) -> list[str]:
    cols = columns(rows)
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(cols)
        for r in rows:
            w.writerow([_cell(r.get(c)) for c in cols])
    return cols


def _typed(cell: str) -> Any:
    """A CSV cell as the value it was written from: empty None, true/false a bool, an integer an
    int, a number a float, else the text."""
    if cell == "":
        return None
    if cell in ("true", "false"):
        return cell == "true"
    try:
        return int(cell)
    except ValueError:
        pass
    try:
        return float(cell)
    except ValueError:
        return cell


def read_csv(path: Path) -> list[dict]:
    """A written sweep.csv's rows, each cell typed back (`_typed`); a table a newer swing-mjx
    wrote in a layout this one does not know is refused in one line (a table from before the
    version has none and reads as is)."""
    with open(path, newline="") as fh:
        rows = [{k: _typed(v) for k, v in r.items()} for r in csv.DictReader(fh)]
    for r in rows:
        rundir.check_version(r.get("schema_version", 1), path)
    return rows


def grid_keys(rows: list[dict]) -> list[str]:
    """The point's keys: the columns between `group` and `status` (`row`'s order)."""
    cols = columns(rows)
    if "group" not in cols or "status" not in cols:
        return []
    return cols[cols.index("group") + 1 : cols.index("status")]


def format_table(rows: list[dict], keys: list[str]) -> str:
    """What a sweep prints on stdout: a point's keys and its headline figures."""
    show = [
        "point",
        *keys,
        "status",
        "fitness",
        "clubhead_velocity_mps.x",
        "dynamic_loft_deg",
        "face_angle_deg",
    ]
    show += ["checks_passed"]
    heads = [{"clubhead_velocity_mps.x": "gx"}.get(c, c) for c in show]
    cells = [heads] + [[_cell(r.get(c)) or "-" for c in show] for r in rows]
    widths = [max(len(r[i]) for r in cells) for i in range(len(show))]
    return "\n".join("  ".join(c.rjust(w) for c, w in zip(r, widths)) for r in cells)


def _num(v: Any) -> float:
    return float(v) if pts.is_number(v) else np.nan


def figures(rows: list[dict], axes: dict[str, list], sets: list[dict], out: Path) -> list[Path]:
    """Heat maps over the first two grid axes, or lines against the one axis (module docstring)."""
    names = list(axes)
    if len(names) >= 2:
        return [_heat(rows, names, axes, sets, out)]
    if len(names) == 1:
        return [_lines(rows, names[0], axes[names[0]], sets, out)]
    return [_lines(rows, "point", [r["point"] for r in rows], [{}], out)]


def _matches(r: dict, fixed: dict) -> bool:
    return all(r.get(k) == pts.values({k: v})[k] for k, v in fixed.items())


def _slices(names: list[str], axes: dict[str, list], sets: list[dict]) -> list[dict]:
    """One fixed combination of the point set and the axes past the first two per panel row."""
    rest = names[2:]
    return [{**s, **dict(zip(rest, c))} for s in sets for c in itertools.product(*(axes[k] for k in rest))]


def _heat(rows: list[dict], names: list[str], axes: dict[str, list], sets: list[dict], out: Path) -> Path:
    plt = plots.plt
    a, b = names[0], names[1]
    slices = _slices(names, axes, sets)
    extra = 0.25 * max((len(f) for f in slices), default=0)  # a title line per fixed key
    fig, axs = plt.subplots(len(slices), 3, figsize=(13, (3.6 + extra) * len(slices)), squeeze=False)
    for si, fixed in enumerate(slices):
        for ci, (col, lab) in enumerate(FIGURE_COLUMNS):
            grid = np.full((len(axes[b]), len(axes[a])), np.nan)
            for r in rows:
                if _matches(r, fixed):
                    ia = [pts.values({a: v})[a] for v in axes[a]].index(r[a])
                    ib = [pts.values({b: v})[b] for v in axes[b]].index(r[b])
                    grid[ib, ia] = _num(r.get(col))
            ax = axs[si, ci]
            im = ax.imshow(grid, origin="lower", aspect="auto", cmap="viridis")
            for (ib, ia), v in np.ndenumerate(grid):
                if np.isfinite(v):
                    ax.text(ia, ib, f"{v:.1f}", ha="center", va="center", color="w", fontsize=8)
            ax.set_xticks(range(len(axes[a])), [str(v) for v in axes[a]])
            ax.set_yticks(range(len(axes[b])), [str(v) for v in axes[b]])
            ax.set_xlabel(a)
            ax.set_ylabel(b)
            ax.set_title("\n".join([lab] + [pts.label({k: v}) for k, v in fixed.items()]), fontsize=8)
            fig.colorbar(im, ax=ax, shrink=0.8)
    return plots.save(fig, out / "sweep_heatmap.png")


def _lines(rows: list[dict], key: str, vals: list, sets: list[dict], out: Path) -> Path:
    plt = plots.plt
    fig, axs = plt.subplots(1, 3, figsize=(13, 4))
    cats = [str(pts.values({key: v})[key]) for v in vals]
    for s in sets:
        sel = [r for r in rows if _matches(r, s)]
        xs = [cats.index(str(r[key])) for r in sel]
        for ax, (col, lab) in zip(axs, FIGURE_COLUMNS):
            ax.plot(xs, [_num(r.get(col)) for r in sel], "o-", label=pts.label(s) or None)
            ax.set_ylabel(lab)
    for ax in axs:
        ax.set_xticks(range(len(cats)), cats)
        ax.set_xlabel(key)
        ax.grid(alpha=0.3)
    if any(sets):
        axs[0].legend(fontsize=7)
    return plots.save(fig, out / "sweep_lines.png")
