"""Sweeps over any config keys (sweeps/): the points and their order, which points share a compiled
search, each point's own settings reaching that search (against MuJoCo's C engine with the point's
own config), the run directory, its resume, and the page in a browser."""

import csv
import dataclasses
import json
import logging
import os
import shutil
import signal
import subprocess
import tempfile
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from swing_mjx import cli, config, runtime
from swing_mjx.physics import model
from swing_mjx.search import checkpoints, problem
from swing_mjx.studies.sweeps import points, search, study, sweepdir

# Euler's step: MJX compiles it in seconds, RK4 (the default) in a minute or more (conftest.MJX_STEP)
TINY = [
    "sim.horizon=0.3",
    "sim.dt=0.0005",
    'sim.integrator="euler"',
    'optimiser.engine="mjx"',  # the group's points side by side in one compiled evaluation
    "sweep.population=8",
    "optimiser.checkpoint_every=1",
]
GRID = 'sweep.grid=["timing.tm_scale=0.9,1.1", "shaft.flex=R,X"]'


def test_grid_and_points_expand_in_order():
    sets = ["muscles.tau_act_scale=1.2", "muscles.tau_act_scale=0.8 timing.omega_scale=1.1"]
    sw = config.load(None, [GRID, f"sweep.points={json.dumps(sets)}"]).sweep
    p = points.expand(sw)
    assert len(p) == 8
    assert p[0] == {"muscles.tau_act_scale": 1.2, "timing.tm_scale": 0.9, "shaft.flex": "R"}
    assert [q["shaft.flex"] for q in p[:4]] == ["R", "X", "R", "X"]  # the last axis fastest
    assert p[4] == {
        "muscles.tau_act_scale": 0.8,
        "timing.omega_scale": 1.1,
        "timing.tm_scale": 0.9,
        "shaft.flex": "R",
    }
    # the command line's axis replaces the config's of the same key
    merged = dataclasses.replace(sw, grid=study.merged_grid(sw.grid, ["shaft.flex=S"]))
    assert [q["shaft.flex"] for q in points.expand(merged)] == ["S"] * 4
    # neither: the flexes
    assert points.expand(config.Config().sweep) == [{"shaft.flex": f} for f in config.Config().sweep.flexes]
    # a list value keeps its commas
    assert points.parse_axis("optimiser.onset_fixed=[0, 0.07, 0.17, 0.16],[]")[1] == [
        [0, 0.07, 0.17, 0.16],
        [],
    ]


@pytest.mark.parametrize(
    "sets, message",
    [
        (
            ['sweep.grid=["timing.tm_scale"]'],
            "config key 'sweep.grid': expected KEY=V1,V2,..., got 'timing.tm_scale'",
        ),
        (
            ['sweep.points=["tm_scale=1"]'],
            "config key 'sweep.points': expected SECTION.KEY=..., got 'tm_scale=1'",
        ),
        (
            ['sweep.grid=["timing.nope=1"]'],
            "sweep point 'timing.nope=1': config key 'timing.nope': unknown key (got 1)",
        ),
        (
            ['sweep.grid=["timing.tm_scale=-1"]'],
            "sweep point 'timing.tm_scale=-1': config key 'timing.tm_scale': -1.0 is not allowed: greater than 0",
        ),
        (
            ['sweep.grid=["geometry.top_arm_azimuth_deg=30"]'],
            "sweep point 'geometry.top_arm_azimuth_deg=30': geometry: at the address the arm's lowest "
            "point is behind the golfer (y > 0); this shoulder_axis_* with this top arm (top_arm_*) "
            "cannot reach a ball in front",
        ),
        (
            ['sweep.grid=["shaft.flex=R"]', 'sweep.points=["shaft.flex=X"]'],
            "config key 'sweep.points': shaft.flex is also a grid axis",
        ),
    ],
)
def test_bad_sweep_input_is_one_line_before_any_compile(capsys, sets, message):
    rc = cli.main(["sweep", "configs/quick.toml", "--quick"] + sum([["--set", s] for s in sets], []))
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and err == [f"swing-mjx: error: {message}"]


def test_a_bad_grid_flag_is_one_line(capsys):
    rc = cli.main(["sweep", "configs/quick.toml", "--quick", "--grid", "shaft.flex"])
    assert rc == 2 and capsys.readouterr().err.strip() == (
        "swing-mjx: error: config key '--grid': expected KEY=V1,V2,..., got 'shaft.flex'"
    )


def test_traced_keys_share_a_compiled_search_and_structural_keys_do_not():
    base = config.load("configs/quick.toml")
    pts = [
        {"timing.tm_scale": 0.9},
        {"shaft.flex": "X"},
        {"muscles.torso.tm": 150.0, "muscles.tau_act_scale": 1.2},
        {"geometry.wrist_axis_deg": 60.0},
        {"sim.dt": 0.0004},
        {"shaft.flex": "rigid"},
        {"shaft.flex": "rigid", "timing.omega_scale": 1.1},
    ]
    cfgs = [points.point_config(base, p) for p in pts]
    g = points.groups(cfgs, base)
    assert [x.members for x in g] == [(0, 1, 2, 3), (4,), (5, 6)]
    assert g[0].geometry_traced and not g[2].geometry_traced
    # a point's traced settings are its own config's: generators, shaft and geometry
    p = points.params_of(cfgs[2], model.build(cfgs[2]), True)
    assert float(p.muscles.tm[0]) == 150.0 and np.allclose(p.muscles.tau_act, 0.024)
    kx, kr = (model.build(c).k for c in (cfgs[1], cfgs[0]))
    assert np.all(kx > kr)


class _Compiles(logging.Handler):
    """The names of the functions JAX compiles while it is attached (jax.log_compiles)."""

    def __init__(self):
        super().__init__(logging.WARNING)
        self.names: list[str] = []

    def emit(self, record):
        if record.getMessage().startswith("Compiling "):
            self.names.append(record.getMessage().split()[1])


@pytest.fixture(scope="module")
def swept(tmp_path_factory):
    """A 2 x 2 grid over two traced keys, 8 members x 1 generation on MJX, with its log and the
    names of the functions it compiled."""
    import jax

    out = tmp_path_factory.mktemp("sweep") / "run"
    cfg = config.load("configs/quick.toml", TINY + [GRID, "sweep.generations=1"])
    lines: list[str] = []
    seen = _Compiles()
    logging.getLogger("jax").addHandler(seen)
    try:
        with jax.log_compiles(True):
            assert study.run_sweep(cfg, out, quick=False, log=lines.append) == 0
    finally:
        logging.getLogger("jax").removeHandler(seen)
    return out, lines, seen.names


def test_two_traced_keys_compile_the_search_once(swept):
    out, lines, compiled = swept
    assert (
        "sweep: 4 points in 1 group(s) of traced settings, one search each (4 points), "
        "on optimiser.engine 'mjx'"
    ) in lines
    assert compiled.count("evaluate_tell") == 1


def test_every_point_searched_with_its_own_settings(swept):
    """The search (MJX, the group's model with each point's traced settings) against MuJoCo's C
    engine with each point's own config at the search's step: the same fitness."""
    out, *_ = swept
    res = [json.loads((out / "points" / f"{i:03d}.json").read_text()) for i in range(4)]
    assert [r["keys"] for r in res][1] == {"timing.tm_scale": 0.9, "shaft.flex": "X"}
    for r in res:
        assert r["fitness"] == pytest.approx(r["report"]["search"]["fitness"], abs=0.01)
    assert len({round(r["fitness"], 3) for r in res}) == 4  # four different swings
    saved = config.load(out / "points" / "003.toml")  # a point's own config, for `optimise`
    assert saved.timing.tm_scale == 1.1 and saved.shaft.flex == "X"


def test_the_table_has_a_row_per_point_and_the_figures_open(swept):
    out, *_ = swept
    rows = list(csv.DictReader(open(out / "sweep.csv")))
    assert [(r["timing.tm_scale"], r["shaft.flex"]) for r in rows] == [
        ("0.9", "R"),
        ("0.9", "X"),
        ("1.1", "R"),
        ("1.1", "X"),
    ]
    for col in ("status", "fitness", "x.onset_torso", "check.gx_mps", "check.gx_mps.pass", "checks_passed"):
        assert col in rows[0]
    with Image.open(out / "sweep_heatmap.png") as im:
        assert im.size[0] > 500
    assert config.load(out / "config.toml").sweep.grid == ("timing.tm_scale=0.9,1.1", "shaft.flex=R,X")


def test_a_killed_sweep_resumes_without_redoing_finished_points(swept, tmp_path):
    out, *_ = swept
    d = tmp_path / "run"
    shutil.copytree(out, d)
    for i in (2, 3):  # killed after point 1's result
        (d / "points" / f"{i:03d}.json").unlink()
    (d / "sweep.csv").unlink()
    kept = (d / "points" / "000.json").stat().st_mtime_ns
    cfg = config.load(d / "config.toml")
    lines: list[str] = []
    assert study.run_sweep(cfg, d, quick=False, log=lines.append, resume=True) == 0
    assert not [s for s in lines if "gen " in s]  # the group's search was not run again
    assert [s.split(":")[0] for s in lines if s.startswith("  point")] == [
        "  point 2 (timing.tm_scale=1.1 shaft.flex=R)",
        "  point 3 (timing.tm_scale=1.1 shaft.flex=X)",
    ]
    assert (d / "points" / "000.json").stat().st_mtime_ns == kept
    assert (d / "sweep.csv").read_text() == (out / "sweep.csv").read_text()


def test_the_sweep_directory_keeps_a_point_only_when_it_is_whole_and_this_points(tmp_path):
    """A point is finished when its result is on disk and names this point; a torn result is redone;
    another point's result is one line naming the file; the provenance is appended, never replaced."""
    cfg = config.merge(config.load("configs/paper.toml"), {"sweep": {"grid": ["shaft.flex=R,X"]}})
    files = sweepdir.SweepDir(tmp_path)
    files.open(cfg, ["swing-mjx", "sweep"], resume=False)
    files.open(cfg, ["swing-mjx", "sweep", "--resume"], resume=True)
    assert len(json.loads((tmp_path / "provenance.json").read_text())["runs"]) == 2
    assert files.finished(0, "shaft.flex=R") is None
    files.save_point(0, {"label": "shaft.flex=R", "fitness": 1.0}, cfg)
    assert files.finished(0, "shaft.flex=R")["fitness"] == 1.0
    assert config.load(files.point_file(0, "toml")) == cfg
    with pytest.raises(
        sweepdir.SweepError, match=r"000.json': holds point 'shaft.flex=R', not 'shaft.flex=X'"
    ):
        files.finished(0, "shaft.flex=X")
    files.point_file(1, "json").write_text('{"label": "shaft.fl')  # killed while writing
    assert files.finished(1, "shaft.flex=X") is None
    other = config.merge(cfg, {"sim": {"dt": 0.001}})
    with pytest.raises(sweepdir.SweepError, match="is another sweep"):
        files.check_resumable(other)


@pytest.mark.slow  # its own two-point compile (~1 min on 2 cores): make test-all
def test_a_search_killed_between_generations_resumes_to_the_same_best(tmp_path):
    cfg = config.load("configs/quick.toml", TINY + ["optimiser.population=8", "optimiser.generations=2"])
    prob = problem.make_problem(cfg)
    cfgs = [points.point_config(cfg, {"timing.tm_scale": s}) for s in (0.9, 1.1)]
    bases = points.stack([points.params_of(c, model.build(c), False) for c in cfgs])
    kern = search.group_kernel(prob, bases, ["a", "b"])
    whole = search.optimise_group(kern, None, lambda s: None)

    def killed(s: str) -> None:  # a cluster's notice during generation 0: the run stops after it
        if s.startswith("  gen    0"):
            os.kill(os.getpid(), signal.SIGTERM)

    ckpt = tmp_path / "group0.npz"
    with pytest.raises(runtime.Interrupted):
        search.optimise_group(kern.warm(), ckpt, killed)
    lines: list[str] = []
    again = search.optimise_group(kern.warm(), ckpt, lines.append)
    assert lines[0] == f"resuming from {ckpt} at generation 1"
    for a, w in zip(again, whole):
        assert a.best_f == w.best_f and np.array_equal(a.best_x, w.best_x)
    other = search.group_kernel(prob, bases, ["a", "c"])
    with pytest.raises(checkpoints.GroupCheckpointError, match="its points differ"):
        search.optimise_group(other, ckpt, lines.append)


def test_resume_refuses_another_sweep(swept, capsys):
    out, *_ = swept
    rc = cli.main(
        ["sweep", "configs/quick.toml", "--out", str(out), "--resume"] + sum([["--set", s] for s in TINY], [])
    )
    err = capsys.readouterr().err.strip().splitlines()
    assert (
        rc == 2
        and len(err) == 1
        and err[0].startswith(f"swing-mjx: error: --resume: '{out}/config.toml' is another sweep")
    )


CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--allow-file-access-from-files",
    "--virtual-time-budget=5000",
]


def _in_chromium(page: Path, shot: Path) -> str:
    """The page's DOM after load, and a screenshot of it, from headless Chromium."""
    with tempfile.TemporaryDirectory() as profile:
        args = [CHROMIUM, *FLAGS, f"--user-data-dir={profile}"]
        dom = subprocess.run(
            args + ["--dump-dom", page.as_uri()], capture_output=True, text=True, timeout=120
        )
        subprocess.run(
            args + [f"--screenshot={shot}", "--window-size=1200,1600", page.as_uri()],
            capture_output=True,
            timeout=120,
        )
    return dom.stdout


@pytest.mark.skipif(CHROMIUM is None, reason="no Chromium (.ci/run installs Debian's)")
@pytest.mark.parametrize("which", ["sweep", "optimise"])
def test_the_page_loads_every_figure_in_headless_chromium(which, swept, tiny_cli_run, tmp_path):
    d = swept[0] if which == "sweep" else tiny_cli_run[1]
    n = len(list(d.glob("*.png")))
    assert n >= (1 if which == "sweep" else 6)
    dom = _in_chromium(d / "index.html", tmp_path / "shot.png")
    assert f'data-images="{n}/{n}"' in dom
    with Image.open(tmp_path / "shot.png") as im:
        assert (
            im.size == (1200, 1600) and len(set(im.convert("L").get_flattened_data())) > 10
        )  # drawn, not blank
    if which == "optimise":
        assert "The paper's checks" in dom and "<h2>Config</h2>" in dom and "git_commit" in dom


def test_the_sequel_is_three_golfers_by_five_shafts_in_two_compiles():
    cfg = study.prepare(config.load("configs/sequel.toml"), quick=True)
    plist, cfgs = study.point_configs(cfg)
    assert len(plist) == 15 and (cfg.optimiser.generations, cfg.optimiser.population) == (5, 64)
    assert [c.shaft.flex for c in cfgs[:5]] == ["L", "R", "S", "X", "rigid"]
    fast = cfgs[10].muscles
    assert cfgs[10].timing.tm_scale == 1.2 and fast.tau_act_scale == 0.8
    g = points.groups(cfgs, cfg)
    assert [len(x.members) for x in g] == [12, 3] and g[1].cfg.shaft.flex == "rigid"
