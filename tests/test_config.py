"""Config loading and the CLI's handling of bad input: one line, exit code 2, nothing written."""

import pytest

from swing_mjx import cli, config


def test_defaults_and_paper_config_agree():
    assert config.load("configs/paper.toml") == config.load()


def test_round_trip(tmp_path):
    cfg = config.load(overrides=["sim.dt=0.0001", "shaft.flex=S"])
    p = tmp_path / "c.toml"
    p.write_text(config.to_toml(cfg))
    assert config.load(p) == cfg


@pytest.mark.parametrize(
    "override, words",
    [
        ("sim.dtt=0.1", ["sim.dtt", "unknown"]),
        ("nosuch.key=1", ["nosuch", "unknown"]),
        ("sim.dt='fast'", ["sim.dt", "number", "fast"]),
        ("timing.duration=[0.1, -0.2, 0.1, 0.1]", ["timing.duration", "-0.2"]),
        ("timing.onset=[0.0, 0.5, 0.1, 0.1]", ["timing.onset", "shoulder", "horizon"]),
        ("sim.horizon=nan", ["sim.horizon", "finite"]),
        ("sim.horizon=-1.0", ["sim.horizon", "-1.0"]),
        ("shaft.flex='Z'", ["shaft.flex", "Z"]),
        ("optimiser.population=2.5", ["optimiser.population", "integer"]),
    ],
)
def test_bad_values_name_key_and_value(override, words):
    with pytest.raises(config.ConfigError) as e:
        config.load(overrides=[override])
    msg = str(e.value)
    assert "\n" not in msg
    for w in words:
        assert w in msg


def test_bad_file(tmp_path):
    p = tmp_path / "bad.toml"
    p.write_text("[sim]\ndt = \n")
    with pytest.raises(config.ConfigError, match="not valid TOML"):
        config.load(p)
    p.write_text("dt = 0.1\n")
    with pytest.raises(config.ConfigError, match="inside a"):
        config.load(p)
    with pytest.raises(config.ConfigError, match="cannot read"):
        config.load(tmp_path / "missing.toml")


def test_nan_in_file(tmp_path):
    p = tmp_path / "nan.toml"
    p.write_text("[timing]\ntm_scale = nan\n")
    with pytest.raises(config.ConfigError, match="timing.tm_scale"):
        config.load(p)


@pytest.mark.parametrize(
    "args",
    [
        ["simulate", "configs/paper.toml", "--set", "sim.horizon=-0.3"],
        ["simulate", "configs/paper.toml", "--set", "timing.duration=[0.1,0.1,-0.1,0.1]"],
        ["simulate", "configs/paper.toml", "--set", "bogus.key=1"],
        ["optimise", "configs/paper.toml", "--set", "optimiser.tournament=0"],
        ["validate", "configs/paper.toml", "--set", "golfer.csv='missing.csv'"],
        ["simulate", "configs/paper.toml", "--set", "geometry.shoulder_axis_azimuth_deg=30"],
        ["simulate", "configs/paper.toml", "--set", "geometry.shoulder_axis_pose=waist"],
        ["simulate", "configs/paper.toml", "--set", "passive.wrist_max_deg=50"],
        ["optimise", "configs/paper.toml", "--set", "optimiser.seed=1e20"],
        ["optimise", "configs/paper.toml", "--set", "optimiser.population=8", "--set", "optimiser.elite=8"],
    ],
)
def test_cli_bad_input_exit_2_nothing_written(tmp_path, capsys, args):
    out = tmp_path / "run"
    assert cli.main(args + ["--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("swing-mjx: error:")
    assert not out.exists()


def test_bench_bad_set_exit_2(capsys):
    assert cli.main(["bench", "--set", "sim.dt=-1.0"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "sim.dt" in err[0]


def test_golfer_path_is_relative_to_its_config_and_saved_absolute(tmp_path, monkeypatch):
    from pathlib import Path

    here = Path("configs/validate.toml").resolve()
    monkeypatch.chdir(tmp_path)
    cfg = config.load(here)
    assert Path(cfg.golfer.csv) == here.parent / "golfer_example.csv"
    saved = tmp_path / "elsewhere" / "config.toml"
    saved.parent.mkdir()
    saved.write_text(config.to_toml(cfg))
    assert config.load(saved) == cfg


@pytest.mark.parametrize(
    "setting, says",
    [
        ("ball.cor=1.5", "config key 'ball.cor': 1.5 is not allowed: from 0 to 1"),
        ("optimiser.population=0", "config key 'optimiser.population': 0 is not allowed: at least 4"),
        (
            'shaft.flex="Q"',
            "config key 'shaft.flex': 'Q' is not allowed: one of L, A, R, S, X, rigid, custom",
        ),
        ("sim.dt=-1", "config key 'sim.dt': -1.0 is not allowed: greater than 0 (unit: s)"),
    ],
)
def test_a_value_out_of_its_range_names_the_range(setting, says):
    with pytest.raises(config.ConfigError) as e:
        config.load("configs/paper.toml", [setting])
    assert str(e.value) == says


def test_every_checked_key_says_what_it_allows():
    """Every range or choice check is a Rule, so its error can name what is allowed."""
    for name, sec in config.sections(config.Config()).items():
        for k, f in config.keys(sec).items():
            check = f.metadata["check"]
            assert check is None or isinstance(check, config.Rule), f"{name}.{k}"
