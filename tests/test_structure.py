"""The package's structure: typed config sections, named genes, the objective registry, no import
circles, short functions; and a third objective that plugs in with one registry entry."""

import ast
import dataclasses
import pathlib

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from swing_mjx import config
from swing_mjx.evaluation import summary
from swing_mjx.measures import objectives
from swing_mjx.physics import controls, simulate
from swing_mjx.physics.simulate import COL
from swing_mjx.search import problem

PKG = pathlib.Path(__file__).resolve().parent.parent / "swing_mjx"


def test_config_sections_are_frozen_and_typed():
    cfg = config.load()
    with pytest.raises(dataclasses.FrozenInstanceError):
        cfg.sim.dt = 1.0
    c2 = config.merge(cfg, {"sim": {"dt": 0.0001}, "segments.arm": {"mass": 4.0}})
    assert (cfg.sim.dt, cfg.segments.arm.mass) == (0.0005, 3.431)  # the original is untouched
    assert (c2.sim.dt, c2.segments.arm.mass) == (0.0001, 4.0)
    assert isinstance(cfg.timing.onset, tuple) and isinstance(cfg.optimiser.population, int)
    # every key has a unit, and the TOML written back names every section
    text = config.to_toml(cfg)
    for name, sec in config.sections(cfg).items():
        assert f"[{name}]" in text
        assert all(f.metadata["unit"] for f in config.keys(sec).values())


def test_unknown_objective_is_one_line_naming_the_known_ones():
    with pytest.raises(config.ConfigError, match="known: carry, speed, validate"):
        objectives.get("fastest")


def test_genes_ravel_and_unravel_like_a_pytree():
    x = np.arange(20, dtype=float).reshape(2, 10)
    c = controls.unravel(controls.ScaledTiming, x)
    assert c.onset.shape == (2, 4) and c.tm_scale.shape == (2,)
    assert np.array_equal(controls.ravel(c, xp=np), x)
    assert controls.names(controls.ScaledTiming)[:2] == ("onset_torso", "onset_shoulder")
    assert controls.names(controls.ScaledTiming)[8:] == ("tm_scale", "omega_scale")
    lo, hi = controls.bounds(controls.ScaledTiming, config.Optimiser())
    assert lo.tolist() == [0.0] * 8 + [0.7, 0.7] and hi[4] == 0.40
    timing, over = controls.split(c)
    assert set(over) == {"tm_scale", "omega_scale"} and np.array_equal(timing.duration, x[:, 4:8])


def _module(p: pathlib.Path) -> str:
    """A file's dotted module name inside the package ("run", "sweeps.points")."""
    parts = p.relative_to(PKG).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _package_imports() -> dict[str, set[str]]:
    """Every module's imports of the package's own modules, subpackages included."""
    graph = {}
    for p in PKG.rglob("*.py"):
        here = _module(p).split(".")
        pkg = here if p.name == "__init__.py" else here[:-1]
        deps = set()
        for node in ast.walk(ast.parse(p.read_text())):
            if isinstance(node, ast.ImportFrom) and node.level >= 1:
                root = pkg[: len(pkg) - (node.level - 1)] if node.level > 1 else pkg
                stem = root + (node.module.split(".") if node.module else [])
                names = [".".join(stem + [a.name]) for a in node.names]
                deps |= {".".join(stem)} if node.module else set(names)
                deps |= {n for n in names if (PKG / (n.replace(".", "/") + ".py")).exists()}
        graph[_module(p)] = {d for d in deps if d and d != _module(p)}
    return graph


def test_the_import_graph_sees_subpackages():
    graph = _package_imports()
    assert "studies.sweeps.points" in graph and "config" in graph["studies.sweeps.points"]
    assert (
        "search.kernel" in graph["studies.sweeps.search"]
        and "physics.simulate" in graph["studies.sweeps.search"]
    )


def test_one_checkpoint_format_and_one_resume_rule():
    """The keys a resume may change are read in one place (checkpoints.resume_differences), which
    the run and the sweep both call; the run loop stays short."""
    readers = [p.relative_to(PKG).as_posix() for p in PKG.rglob("*.py") if "RESUMABLE_KEYS" in p.read_text()]
    assert readers == ["search/checkpoints.py"]
    callers = {
        p.relative_to(PKG).as_posix() for p in PKG.rglob("*.py") if "resume_differences(" in p.read_text()
    }
    assert {"search/checkpoints.py", "studies/sweeps/sweepdir.py"} <= callers
    assert len((PKG / "search/run.py").read_text().splitlines()) <= 260  # a sweep group's loop too


def test_a_run_directorys_file_names_are_spelled_once():
    """Every file a run directory holds is named in rundir.py alone (RunDir and its constants)."""
    import re

    from swing_mjx import rundir

    names = [rundir.CONFIG, rundir.PROVENANCE, rundir.BEST, rundir.SUMMARY, rundir.SWEEP, rundir.HISTORY]
    names += [rundir.CHECKPOINT, rundir.MODEL, rundir.PAGE, rundir.TRAJECTORY + ".npz"]
    spelled = {
        p.relative_to(PKG).as_posix(): n
        for p in PKG.rglob("*.py")
        if p.name != "rundir.py"
        for n in names
        if re.search(rf"[\"']{re.escape(n)}[\"']", p.read_text())
    }
    assert not spelled, spelled


def test_the_package_shows_its_layers_as_folders():
    """The model and simulation, the measures, the search, the evaluation, the outputs and the
    studies each a subpackage; at most 12 modules at the top (the app: cli, commands, and what
    every layer shares)."""
    layers = {d.name for d in PKG.iterdir() if (d / "__init__.py").is_file()}
    assert set(LAYER_ORDER) <= layers
    top = sorted(p.name for p in PKG.glob("*.py"))
    assert len(top) <= 12, top


def test_no_import_circles():
    """Also counting imports inside functions."""
    graph = _package_imports()
    state: dict[str, int] = {}

    def visit(m: str, path: list[str]) -> None:
        if state.get(m) == 1:
            pytest.fail("import circle: " + " -> ".join(path + [m]))
        if state.get(m) == 2 or m not in graph:
            return
        state[m] = 1
        for d in sorted(graph[m]):
            visit(d, path + [m])
        state[m] = 2

    for m in sorted(graph):
        visit(m, [])


def test_no_long_functions():
    long = []
    for p in PKG.rglob("*.py"):
        for node in ast.walk(ast.parse(p.read_text())):
            if isinstance(node, ast.FunctionDef) and node.end_lineno - node.lineno + 1 > 60:
                long.append(f"{p.name}:{node.name}")
    assert not long


def _total_speed(s: simulate.Summary, ball: jax.Array, pen: config.Penalty) -> jax.Array:
    """A third objective: the clubhead's whole speed at impact minus the same penalties."""
    v = s.at_impact[COL["v_x"] : COL["v_z"] + 1]
    hit = jnp.where(s.impact, jnp.sqrt(v @ v), 0.0)
    return hit - sum(objectives.penalties(s, ball, pen).values())


@pytest.fixture
def total_speed():
    obj = objectives.register(objectives.Objective("total_speed", controls.Timing, "m/s", _total_speed))
    yield obj
    del objectives.OBJECTIVES["total_speed"]


def test_a_third_objective_is_one_registry_entry(total_speed, su):
    cfg = config.load("configs/paper.toml", ["optimiser.objective='total_speed'"])
    prob = problem.make_problem(cfg, su)
    assert prob.objective is total_speed and prob.names == controls.names(controls.Timing)
    x = controls.ravel(controls.from_config(controls.Timing, cfg.timing), xp=np)
    _, rep, f = summary.evaluate_member(prob, x)
    speed = rep["clubhead_speed_mps"] - sum(rep["penalties"].values())
    assert f == pytest.approx(speed, abs=1e-3) and rep["objective"] == "total_speed"
    assert f > rep["clubhead_velocity_mps"][0] - sum(rep["penalties"].values())  # not Gx


# each imports only those before it
LAYER_ORDER = ["physics", "measures", "search", "evaluation", "outputs", "studies"]
APP = {"cli", "commands", "pipeline", "__main__"}  # the app: the pipeline and the commands


def _layer(module: str) -> int:
    head = module.split(".")[0]
    if head in APP:
        return len(LAYER_ORDER)
    return LAYER_ORDER.index(head) if head in LAYER_ORDER else -1  # the shared top: config, rundir, ...


def test_the_outputs_only_write():
    """The outputs turn results into files and text: none simulates, searches or scores a swing
    (the evaluation layer does), so the report's cost is all in evaluation/."""
    runs = {"physics.native", "search.native_search", "search.run", "search.kernel"}
    runs |= {"evaluation.analysis", "evaluation.repeatability"}
    deps = {d for m, ds in _package_imports().items() if m.startswith("outputs.") for d in ds}
    assert not deps & runs, deps & runs
    calls = ("native.trajectory", "summary_jit", "evaluate_member", "evaluate_each", ".analyse(")
    for p in (PKG / "outputs").glob("*.py"):
        assert not [c for c in calls if c in p.read_text()], p.name


def test_no_layer_imports_one_above_it():
    ups = [
        f"{m} -> {d}"
        for m, deps in _package_imports().items()
        for d in deps
        if d not in LAYER_ORDER and _layer(d) > _layer(m)
    ]
    assert not ups, ups


def test_the_tests_mirror_the_package():
    """A folder of tests per layer (tests/physics/, tests/search/, ...); the cross-cutting ones
    (structure, robustness, packaging, the docs, the CLI's start) at the top."""
    tests = pathlib.Path(__file__).resolve().parent
    for layer in LAYER_ORDER:
        assert (PKG / layer).is_dir() and list((tests / layer).glob("test_*.py")), layer
    layer_modules = {p.stem for layer in LAYER_ORDER for p in (PKG / layer).rglob("*.py")}
    top = [p.stem.removeprefix("test_") for p in tests.glob("test_*.py")]
    assert not [t for t in top if t in layer_modules], top


def test_no_date_in_the_package_but_a_records_name():
    """The code states contracts; when a finding was made is its record's (a date appears only as
    an experiment folder's name)."""
    import re

    hits = [
        f"{p.relative_to(PKG)}:{n}"
        for p in PKG.rglob("*.py")
        for n, line in enumerate(p.read_text().splitlines(), 1)
        if re.search(r"(?<!experiments/)\b20\d\d-\d\d-\d\d\b(?!_)", line)
    ]
    assert not hits, hits


def test_the_research_choices_live_in_the_config_of_record():
    """Every research choice of the default (a field read from configs/paper.toml, `schema._r`) is
    written in that file alone: none of their values with four or more significant digits (the
    reading of the geometry, the optimum's timing) appears in the package's code."""
    import dataclasses

    from swing_mjx import schema

    assert schema.RECORD.resolve() == (PKG.parent / "configs" / "paper.toml").resolve()
    recorded = [
        (f"{name}.{f.name}", getattr(sec, f.name))
        for name, sec in config.sections(config.Config()).items()
        for f in dataclasses.fields(sec)
        if f.metadata.get("record")
    ]
    assert {"geometry.shoulder_axis_tilt_deg", "timing.onset", "optimiser.strategy"} <= {
        k for k, _ in recorded
    }
    numbers = {
        repr(float(x))
        for _, v in recorded
        for x in (v if isinstance(v, tuple) else (v,))
        if isinstance(x, float) and len(repr(abs(x)).replace(".", "").strip("0").split("e")[0]) >= 4
    }
    assert len(numbers) > 10
    code = "\n".join(p.read_text() for p in PKG.rglob("*.py"))
    assert not [n for n in sorted(numbers) if n in code]
