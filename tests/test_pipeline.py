"""The optimise pipeline as a library call (pipeline.py): `swing_mjx.optimise(cfg, run_dir)` makes
the run the CLI makes, and keeps the run directory's rules."""

import json

import pytest
from conftest import TINY

import swing_mjx
from swing_mjx import config, rundir
from swing_mjx.outputs import report


def test_optimise_from_python_writes_the_run_the_cli_writes(tiny_cli_run, tmp_path):
    rc, cli_out, stdout, _ = tiny_cli_run
    assert rc == 0
    cfg = config.load("configs/quick.toml", TINY)
    done = swing_mjx.optimise(cfg, tmp_path / "run", log=lambda s: None)
    assert isinstance(done, swing_mjx.pipeline.RunResult) and done.run_dir.root == tmp_path / "run"
    a = json.loads((cli_out / rundir.BEST).read_text())
    b = json.loads(done.run_dir.best.read_text())
    assert a == b == json.loads(stdout) == json.loads(report.to_json(done.result))
    assert done.fitness == a["fitness"] and done.variables == a["variables"]
    listed = lambda d: sorted(p.relative_to(d).as_posix() for p in d.rglob("*") if p.is_file())  # noqa: E731
    assert listed(tmp_path / "run") == listed(cli_out)
    assert (tmp_path / "run" / rundir.CONFIG).read_text() == (cli_out / rundir.CONFIG).read_text()


def test_optimise_from_python_never_overwrites_a_run(tiny_cli_run):
    _, cli_out, _, _ = tiny_cli_run
    with pytest.raises(rundir.RunDirError, match="not empty"):
        swing_mjx.optimise(config.load("configs/quick.toml", TINY), cli_out, log=lambda s: None)


def test_a_run_compiles_each_model_once(monkeypatch, tmp_path, capsys):
    """The pre-flight step check, the problem and the report share the run's compiled model: no
    config's model is compiled twice in one `optimise`, the run's own first (the pre-flight)."""
    from swing_mjx import cli
    from swing_mjx.physics import model

    monkeypatch.setattr(model, "_BUILT", {})
    compiled: list[str] = []
    compile_model = model.compile_model

    def counted(cfg):
        compiled.append(config.to_toml(cfg))
        return compile_model(cfg)

    monkeypatch.setattr(model, "compile_model", counted)
    sets = [a for s in TINY for a in ("--set", s)]
    assert cli.main(["optimise", "configs/quick.toml", "--out", str(tmp_path / "r"), *sets]) == 0
    capsys.readouterr()
    assert len(compiled) == len(set(compiled)) >= 2  # the run's model, the report's step's
    assert compiled[0] == config.to_toml(config.load("configs/quick.toml", TINY))
