"""A sweep's run directory: where each of its files lives, and every read and write of them.

The study (study.py) computes; this is the one place that knows the directory's layout:
- `config.toml`: the whole sweep, `--grid` included, rerunnable; `provenance.json`;
- `points/NNN.json` and `points/NNN.toml`: each point's result and its own config;
- `points/groupK.npz`: the group's search, checkpointed (search.py writes it, in checkpoints.py's
  one format);
- `sweep.csv`, the sweep's figures (table.py, flexes.py) and `index.html`.

`--resume` follows the one resume rule (`checkpoints.resume_differences`): the saved sweep is this
one but for the keys a resumed run may change.
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

from ... import config, rundir
from ...outputs import pages, report
from ...search import checkpoints
from . import flexes, points, table


class SweepError(rundir.RunDirError):
    """A sweep directory that does not belong to this sweep; the message is one line."""


@dataclasses.dataclass(frozen=True)
class SweepDir:
    """The directory `root` of one sweep."""

    root: Path

    def point_file(self, index: int, ext: str) -> Path:
        return self.root / "points" / f"{index:03d}.{ext}"

    def checkpoint(self, group: int) -> Path:
        """Group `group`'s search checkpoint."""
        return self.root / "points" / f"group{group}.npz"

    def check_resumable(self, cfg: config.Config) -> None:
        """`--resume`: the directory's saved sweep is this (prepared) one, but for the keys a resumed
        run may change."""
        saved = rundir.RunDir(self.root).config
        if saved.is_file():
            differ = checkpoints.resume_differences(config.load(saved), cfg)
            if differ:
                raise SweepError(f"--resume: '{saved}' is another sweep ({', '.join(differ[:3])} differ)")

    def open(self, cfg: config.Config, argv: list[str] | None, resume: bool) -> None:
        """Make the directory ready: checked against the saved sweep (`resume`), this invocation
        appended to its provenance, and the sweep's config saved, rerunnable."""
        (self.root / "points").mkdir(parents=True, exist_ok=True)
        if resume:
            self.check_resumable(cfg)
        rundir.record(self.root, cfg, argv)
        rundir.RunDir(self.root).config.write_text(config.to_toml(cfg))

    def finished(self, index: int, label: str) -> dict | None:
        """Point `index`'s saved result, where it is on disk and is this point's (`label`)."""
        path = self.point_file(index, "json")
        if not path.is_file():
            return None
        try:
            res = json.loads(path.read_text())
        except ValueError:
            return None  # a torn write: redo the point
        rundir.check_version(res.get("schema_version", 1), path)
        if res.get("label") != label:
            raise SweepError(f"'{path}': holds point '{res.get('label')}', not '{label}'")
        return res

    def save_point(self, index: int, result: dict, cfg: config.Config) -> None:
        """Point `index`'s config, then its result (the result's presence marks it done)."""
        self.point_file(index, "toml").write_text(config.to_toml(cfg))
        report.save_json(self.point_file(index, "json"), {"schema_version": rundir.SCHEMA_VERSION, **result})

    def write_results(self, cfg: config.Config, rows: list[dict], keys: list[str], fixed=None) -> list[str]:
        """`sweep.csv`, the figures over the grid's axes, the flex sweep's fixed-swing table and
        figures (`fixed`: its rows and curves, flexes.py) and `index.html`; the names written."""
        table.write_csv(rundir.RunDir(self.root).sweep, rows)
        axes, sets = points.axes_and_sets(cfg.sweep)
        figs = table.figures(rows, axes, sets, self.root)
        if fixed is not None:
            figs += flexes.write(self.root, *fixed)
        pages.sweep_page(self.root, rows, keys, figs)
        return [rundir.SWEEP, *(p.name for p in figs), rundir.PAGE]
