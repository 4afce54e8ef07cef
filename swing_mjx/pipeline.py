"""`optimise` as a library call: a config's search, the polish where it is on, the optimum
re-simulated on the C engine and reported, and the run directory's files.

    from swing_mjx import config, optimise
    done = optimise(config.load("configs/paper.toml"), "runs/paper")
    done.fitness, done.result["report"]["clubhead_velocity_mps"]

`swing-mjx optimise` is this call (commands.py adds the printed result and the exit codes), so a
run made from Python and one made from the command line are the same run, file for file. The run
directory follows rundir.py's rules: claimed and locked for the run, a finished run never
overwritten (`resume` continues one from its checkpoint), `best.json` written last.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import config, distributed, rundir, runtime
from .evaluation import analysis
from .measures.trajectory import Trajectory
from .outputs import pages, plots, report, swingfiles
from .search import checkpoints, problem, restarts, run
from .studies import best_known


@dataclass(frozen=True)
class RunResult:
    """A finished optimise run: the search's own end, the result record (`best.json`'s content,
    versioned by `rundir.SCHEMA_VERSION`: the optimum after the polish, its report, how the search
    ended) and the run directory it was written to (None: nothing written)."""

    search: run.SearchResult
    result: dict
    run_dir: rundir.RunDir | None

    @property
    def fitness(self) -> float:
        return float(self.result["fitness"])

    @property
    def variables(self) -> dict[str, float]:
        return dict(self.result["variables"])


def optimise(
    cfg: config.Config,
    out: Path | str | None = None,
    resume: bool = False,
    log: Callable[[str], None] | None = None,
    argv: list[str] | None = None,
    claimed: bool = False,
) -> RunResult | None:
    """Run `cfg`'s optimisation into the run directory `out` (None: nothing written); `resume`
    continues its checkpoint. `argv`: the command line the provenance records; `claimed`: the
    caller holds `out`'s lock already (the CLI). Returns None in every process of a distributed
    run but the first, which reports and writes. Raises runtime.Interrupted (SIGTERM or SIGINT,
    checkpointed) and rundir.WriteError (a write failed, what was written before intact)."""
    log = log or runtime.say
    out = None if out is None else Path(out)
    writer = distributed.writer()
    lock, toml = None, config.to_toml(cfg)
    if out is not None and writer and not claimed:
        need = checkpoints.CHECKPOINT if resume else None
        lock = rundir.claim(out, resume, False, need, toml)
    rd = None if out is None else rundir.RunDir(out)  # the run's files, by what each holds
    try:
        if rd is not None and writer:
            rd.config.write_text(toml)
            rundir.record(rd.root, cfg, argv)
        log("building the model ...")
        prob = problem.make_problem(cfg)
        res = run.optimise(prob, rd, resume, log=log if writer else lambda s: None, write=writer)
        if not writer:  # process 0 reports and writes
            return None
        ckpt = None if rd is None else rd.checkpoint
        with runtime.Signals(rd is not None, writing=res.generations_run, checkpoint=ckpt):
            return finish(prob, res, rd, log)
    finally:
        if lock is not None:
            lock.close()


def finish(
    prob: problem.Problem, res: run.SearchResult, rd: rundir.RunDir | None, log: Callable[[str], None]
) -> RunResult:
    """After the search: the polish, the report of the optimum re-simulated, the result record and,
    with a run directory `rd`, the run's files (the result last)."""
    best, fitness = res.best_x, float(res.best_f)
    polish = _polish(prob, best, log)
    if polish is not None and polish["improved"]:
        best, fitness = polish["x"], polish["fitness"]
    rep, traj = analysis.analyse(prob, best, fitness, log)  # the search's fitness of `best`
    result = _result(prob, res, best, fitness, rep, polish)
    if rd is not None:
        _save_optimum(rd, prob, res, result, traj, log)
    return RunResult(res, result, rd)


def _polish(prob: problem.Problem, best: np.ndarray, log: Callable[[str], None]) -> dict | None:
    opt = prob.cfg.optimiser
    if opt.polish_steps <= 0:
        return None
    from .search import polish

    steps = int(opt.polish_steps)
    if opt.polish_method == "adam":
        log(f"gradient polish of the search's best ({steps} steps) ...")
        out = polish.polish(prob, best, steps, opt.polish_lr, log=log)
    else:
        log(
            f"polishing the search's best: a local CMA-ES, {opt.polish_members} members x {steps} generations"
            f" at {opt.polish_sigma:g} of each range, on MuJoCo's C engine ..."
        )
        out = polish.local_cmaes(prob, best, log=log, **polish.config_args(opt))
    return {"method": opt.polish_method, **out}


def _save_optimum(
    rd: rundir.RunDir,
    prob: problem.Problem,
    res: run.SearchResult,
    result: dict,
    traj: Trajectory,
    log: Callable[[str], None],
) -> None:
    """The run's files, its result last: a directory without it is not a finished run."""
    out = rd.root
    rd.best.unlink(missing_ok=True)  # a resumed run's earlier one, until this one is whole
    checkpoints.write_history(rd.history, res.history)
    log("writing the trajectory, its exports and figures ...")
    swingfiles.write_swing(out, prob, traj, result["report"])
    plots.convergence(res.history, out, prob.objective.unit)
    if prob.golfer is not None:
        plots.golfer_fit(prob.golfer, traj.rows, out)
    pages.run_page(out, result, "optimise")
    report.save_json(rd.best, result)
    log(
        f"results in {out}/: {rundir.BEST}, {rundir.HISTORY}, {rundir.CHECKPOINT}, convergence.png, "
        f"{swingfiles.SWING_FILES}, {rundir.PAGE}"
    )


def _result(
    prob: problem.Problem,
    res: run.SearchResult,
    best: np.ndarray,
    fitness: float,
    rep: dict,
    polish: dict | None,
) -> dict:
    """The result file's content (rundir.BEST): the optimum, its report and how the search ended."""
    opt = prob.cfg.optimiser
    result = {
        "schema_version": rundir.SCHEMA_VERSION,
        "objective": opt.objective,
        "status": rep["status"],
        "variables": dict(zip(prob.names, map(float, best))),
        "fitness": fitness,
        "ga_fitness": float(res.best_f),
        "generations": int(opt.generations),
        "generations_run": int(res.history[-1][0]),
        "stopped": res.stopped,
        "population": int(opt.population),
        "report": rep,
    }
    if hasattr(res.state, "restarts"):  # restarts.py: how often each of Hansen's tests restarted a search
        counts = np.asarray(res.state.restarts).tolist()
        result["restarts"] = dict(zip(restarts.RESTART_TESTS, map(int, counts)))
    if opt.timing_jitter_ms > 0:  # jitter.py: `fitness` is the mean over the perturbed swings
        result["timing_jitter"] = {
            "ms": float(opt.timing_jitter_ms),
            "samples": int(opt.timing_jitter_samples),
            "seed": int(opt.timing_jitter_seed),
        }
    if polish is not None:
        result["polish"] = {k: v for k, v in polish.items() if k != "x"}
    known = best_known.standing(prob.cfg, fitness)
    if known is not None:
        result["best_known"] = known
    if prob.golfer is not None:
        names = ("torso", "arm", "club")
        result["golfer_fit_r2"] = dict(zip(names, map(float, prob.golfer.r2)))
        result["golfer_cutoff_hz"] = dict(zip(names, map(float, prob.golfer.cutoff_hz)))
        if np.all(np.isfinite(prob.golfer.noise_deg)):  # chosen by residual analysis
            result["golfer_noise_deg"] = dict(zip(names, map(float, prob.golfer.noise_deg)))
    return result
