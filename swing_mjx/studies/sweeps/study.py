"""A sweep from start to end: its points, one compiled search per group, a report per point, and
the table.

Each group of points (points.py) is searched at once (search.py). Then each point's optimum is
re-simulated on MuJoCo's C engine with the point's own config, at the report's accuracy, with the
paper's checks (`analysis.analyse`), exactly as `optimise` reports a run. The search's fitness
stands beside the C engine's fitness at the search's own step (`report.search`), so a point whose
traced settings did not reach the search would show.

The run directory follows `optimise`'s rules (rundir.py); its layout, and every read and write of
it, is sweepdir.py's.

`--resume` keeps every point whose result is on disk and continues a group's search from its
checkpoint, so a killed sweep redoes no finished point.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np

from ... import config, distributed, rundir, runtime
from ...evaluation import analysis
from ...physics import model
from ...search import problem
from . import flexes, points, search, table
from .sweepdir import SweepDir


def merged_grid(own: tuple[str, ...], extra: list[str]) -> tuple[str, ...]:
    """The config's grid axes with `--grid`'s replacing those of the same key."""
    keys = {points.parse_axis(a, "--grid")[0] for a in extra}
    return tuple(a for a in own if points.parse_axis(a)[0] not in keys) + tuple(extra)


def prepare(cfg: config.Config, quick: bool, grid: list[str] | None = None) -> config.Config:
    """The sweep's config as it runs: its generations and population (`--quick`: 5 x 64) and the
    command line's grid, so that the saved config reruns the same sweep."""
    sw = cfg.sweep
    gens, pop = (5, 64) if quick else (sw.generations, sw.population)
    upd: dict = {"optimiser": {"generations": gens, "population": pop}}
    if grid:
        upd["sweep"] = {"grid": list(merged_grid(sw.grid, grid))}
    return config.merge(cfg, upd)


def point_configs(cfg: config.Config) -> tuple[list[dict], list[config.Config]]:
    """Every point of the (prepared) sweep and its checked config; raises config.ConfigError with
    one line for a bad axis, point, key or value (the CLI calls it before any compile)."""
    plist = points.expand(cfg.sweep)
    return plist, [points.point_config(cfg, p) for p in plist]


def _search(k: int, g: points.Group, cfgs: list, labels: list, files: SweepDir | None, log) -> list:
    """Group `k`'s search on the config's engine: MJX reads each point's Params, the C engine each
    point's own problem (its model built from its config, as `optimise` builds it)."""
    prob = problem.make_problem(g.cfg)
    native = g.cfg.optimiser.engine == "native"
    probs = tuple(problem.make_problem(cfgs[i]) for i in g.members) if native else ()
    builts = [p.setup.built for p in probs] or [model.build(cfgs[i]) for i in g.members]
    bases = points.stack([points.params_of(cfgs[i], b, g.geometry_traced) for i, b in zip(g.members, builts)])
    kern = search.group_kernel(prob, bases, [labels[i] for i in g.members], probs)
    ckpt = None if files is None else files.checkpoint(k)
    log(
        f"group {k}: {len(g.members)} points x {g.cfg.optimiser.population} members, "
        f"{g.cfg.optimiser.generations} generations ({g.cfg.optimiser.strategy}, "
        f"on {kern.engine.describe}) ..."
    )
    return search.optimise_group(kern, ckpt, log)


def _report(i: int, k: int, point: dict, cfg: config.Config, res, log) -> dict:
    """Point `i`'s result: its optimum (`res`, its search's result) re-simulated on the C engine."""
    prob = problem.make_problem(cfg)
    rep, _ = analysis.analyse(prob, res.best_x, log=log)
    return {
        "point": i,
        "label": points.label(point),
        "keys": point,
        "group": k,
        "status": rep["status"],
        "fitness": float(res.best_f),
        "generations_run": res.generations_run,
        "stopped": res.stopped,
        "variables": dict(zip(prob.names, map(float, res.best_x))),
        "report": rep,
    }


def _point_line(i: int, label: str, r: dict) -> str:
    rep = r["report"]
    gx = rep["clubhead_velocity_mps"][0] if rep.get("impact") else None
    gx_s = "no impact" if gx is None else f"Gx {gx:.2f} m/s"
    report_fitness = rep.get("fitness")
    by_report = "" if report_fitness is None else f", the report's fitness {report_fitness:.3f}"
    return (
        f"  point {i} ({label}): {gx_s}, the search's fitness {r['fitness']:.3f}{by_report}, "
        f"checks {rep.get('checks_passed', '-')}"
    )


def _run_groups(plist, cfgs, grps, files: SweepDir | None, writer, log) -> dict[int, dict]:
    labels = [points.label(p) for p in plist]
    results: dict[int, dict] = {}
    for k, g in enumerate(grps):
        for i in g.members:
            if files is not None and (r := files.finished(i, labels[i])) is not None:
                results[i] = r
        todo = [i for i in g.members if i not in results]
        if not todo:
            log(f"group {k}: all {len(g.members)} points done already")
            continue
        res = _search(k, g, cfgs, labels, files, log)
        if not writer:
            continue
        for j, i in enumerate(g.members):
            if i in todo:
                results[i] = _report(i, k, plist[i], cfgs[i], res[j], log)
                if files is not None:
                    files.save_point(i, results[i], cfgs[i])
                log(_point_line(i, labels[i], results[i]))
    return results


def run_sweep(
    cfg: config.Config,
    out: Path | None,
    quick: bool,
    log: Callable[[str], None] = print,
    grid: list[str] | None = None,
    resume: bool = False,
    argv: list[str] | None = None,
) -> int:
    """Run the sweep (`prepare`'s) and write it into `out` (None: nothing written); `argv` is the
    command line its provenance records."""
    cfg = prepare(cfg, quick, grid)
    plist, cfgs = point_configs(cfg)
    grps = points.groups(cfgs, cfg)
    writer = distributed.writer()  # every process searches, process 0 reports and writes
    if not writer:
        log = lambda s: None  # noqa: E731
    files = SweepDir(out) if out is not None and writer else None
    log(
        f"sweep: {len(plist)} points in {len(grps)} group(s) of traced settings, one search each "
        f"({', '.join(str(len(g.members)) for g in grps)} points), on optimiser.engine '{cfg.optimiser.engine}'"
    )
    if files is not None:
        files.open(cfg, argv, resume)
    try:
        results = _run_groups(plist, cfgs, grps, files, writer, log)
    except runtime.Interrupted as e:
        log(
            f"swing-mjx: stopped by {e.signame} after generation {e.gen}, checkpoint in {e.checkpoint}: "
            "continue with the same command and --resume"
        )
        return runtime.EXIT_INTERRUPTED
    if not writer:
        return 0
    group_of = {i: k for k, g in enumerate(grps) for i in g.members}
    rows = [table.row(i, group_of[i], plist[i], results[i]) for i in range(len(plist))]
    keys = list(dict.fromkeys(k for p in plist for k in p))
    print(table.format_table(rows, keys), flush=True)  # the results on stdout, progress on stderr
    if files is not None:
        fixed = _flex_fixed(cfg, cfgs, results, log)
        names = files.write_results(cfg, rows, keys, fixed)
        log(
            f"results in {files.root}/: {', '.join(names)}, points/ (a result and a config per point), "
            f"{rundir.CONFIG}"
        )
    return 0


def _flex_fixed(cfg: config.Config, cfgs, results, log: Callable[[str], None]) -> tuple[list, dict] | None:
    """A flex sweep's fixed swing (flexes.py) beside each flex's optimum: its rows and curves; None
    for any other sweep, or one with no flexible shaft."""
    axes, sets = points.axes_and_sets(cfg.sweep)
    flexible = [i for i, c in enumerate(cfgs) if not points.rigid(c)]
    if list(axes) != ["shaft.flex"] or sets != [{}] or not flexible:
        return None
    prob = problem.make_problem(cfgs[flexible[0]])
    params = {
        cfgs[i].shaft.flex: flexes.flex_params(cfg, cfgs[i].shaft.flex, prob.default_params) for i in flexible
    }
    opt_rows = []
    for i, c in enumerate(cfgs):
        r = results[i]
        p = params.get(c.shaft.flex)
        cpm, fcpm, k = (np.inf, np.inf, None) if p is None else (p[1], p[2], np.asarray(p[0].stiffness))
        opt_rows.append(flexes.row(c.shaft.flex, cpm, fcpm, k, "optimised", r["fitness"], r["report"]))
    r_opt = next((results[i] for i in flexible if cfgs[i].shaft.flex == "R"), None)
    x = np.asarray(list(r_opt["variables"].values())) if r_opt is not None else analysis.config_member(prob)
    log(f"the R shaft's optimum swung with each of {len(params)} flexible shafts (C engine) ...")
    fixed_rows, curves = flexes.fixed_swing(prob, params, x)
    return opt_rows + fixed_rows, curves
