"""Golfer CSV: clear one-line errors for malformed files; filtering and polynomial fits."""

import numpy as np
import pytest

from swing_mjx.measures import kinematics as kin

HEAD = "time (s), torso (deg), arm (deg), club (deg)"


def write(tmp_path, body, head=HEAD):
    p = tmp_path / "g.csv"
    p.write_text(head + "\n" + body)
    return p


def good_rows(n=150, dt=0.002):
    t = np.arange(n) * dt
    return t, np.column_stack([-90 + 600 * t**2, 150 - 900 * t**2, -100 - 1500 * t**2])


@pytest.mark.parametrize(
    "body, head, words",
    [
        ("0,1,2,3\n", "t, a, b, c", ["line 1", "header"]),
        ("0,1,2\n", HEAD, ["line 2", "expected 4 values"]),
        ("0,1,x,3\n", HEAD, ["line 2", "not a number"]),
        ("0,1,nan,3\n", HEAD, ["line 2", "non-finite"]),
        ("0,1,2,3\n" * 5, HEAD, ["at least 20"]),
        (
            "".join(f"{t},1,2,3\n" for t in [0, 1, 2, 2] + list(range(3, 30))),
            HEAD,
            ["line 5", "time must increase"],
        ),
    ],
)
def test_malformed_files(tmp_path, body, head, words):
    with pytest.raises(kin.KinematicsError) as e:
        kin.read_csv(write(tmp_path, body, head))
    msg = str(e.value)
    assert "\n" not in msg and "g.csv" in msg
    for w in words:
        assert w in msg


def test_line_numbers_count_comment_lines(tmp_path):
    t, ang = good_rows(40)
    rows = [f"{a}, {b}, {c}, {d}" for a, (b, c, d) in zip(t, ang)]
    rows[29] = "0.058, 1, x, 3"  # file line 3 comments + header + 30 = 34
    p = tmp_path / "g.csv"
    p.write_text("# a\n# b\n# c\n" + HEAD + "\n" + "\n".join(rows) + "\n")
    with pytest.raises(kin.KinematicsError, match="line 34: not a number"):
        kin.read_csv(p)


def test_radians_under_a_degree_header_are_refused(tmp_path):
    t, ang = good_rows()
    p = tmp_path / "g.csv"
    kin.write_csv(p, t, np.deg2rad(ang))
    with pytest.raises(kin.KinematicsError, match="radians"):
        kin.read_csv(p)
    kin.write_csv(p, t, ang)
    assert kin.read_csv(p)[1].shape == (len(t), 3)


def test_missing_file(tmp_path):
    with pytest.raises(kin.KinematicsError, match="cannot read"):
        kin.read_csv(tmp_path / "none.csv")


def test_fit_recovers_smooth_curves_through_noise(tmp_path):
    t, ang = good_rows()
    rng = np.random.default_rng(0)
    noisy = ang + rng.normal(0, 0.3, ang.shape)
    p = tmp_path / "g.csv"
    kin.write_csv(p, t, noisy, comment="test data")
    g = kin.load(p, cutoff_hz=12.0, degree=6, start="file")
    assert np.all(g.r2 > 0.99)
    for k in range(3):
        err = np.polyval(g.coef[k], t) - ang[:, k]
        assert np.sqrt(np.mean(err**2)) < 0.2 and np.abs(err).max() < 0.5


def test_downswing_starts_at_first_torso_rotation_toward_target():
    t = np.arange(200) * 0.002
    torso = -90 + np.where(t < 0.05, -100 * t, -5 + 2000 * (t - 0.05) ** 2)  # backswing, then through
    ang = np.column_stack([torso, 150 - 500 * t**2, -100 - 800 * t**2])
    g = kin.fit(t, ang, 20.0, 6, start="torso")
    assert 0.04 <= 0.398 - g.t_end <= 0.06


def test_downswing_start_is_the_sample_before_the_torso_first_rises():
    assert kin.downswing_start(np.array([-90.0, -95.0, -97.0, -96.0, -90.0])) == 2
    # through +-180 while turning toward the target is a rise, not a 360 deg fall
    assert kin.downswing_start(np.array([170.0, 160.0, 175.0, -175.0])) == 1
    assert kin.downswing_start(np.array([-90.0, -95.0, -99.0])) == 0  # never turns: the first sample


@pytest.mark.parametrize("sigma", [0.2, 2.0])
def test_residual_analysis_finds_the_noise_and_filters_more_of_a_noisier_signal(sigma):
    """A 2 Hz swing of 30 deg sampled at 500 Hz for a second, with white noise of `sigma` deg: the
    residual analysis's line meets 0 Hz at the noise (within 15 %), and the cutoff it picks lies
    above the signal's 2 Hz, lower for the noisier copy."""
    t = np.arange(500) / 500.0
    clean = 30.0 * np.sin(2 * np.pi * 2.0 * t)
    rng = np.random.default_rng(1)
    cut, noise = kin.residual_cutoff(clean + rng.normal(0.0, sigma, t.shape), 500.0)
    cut_other, _ = kin.residual_cutoff(clean + rng.normal(0.0, 2.2 - sigma, t.shape), 500.0)
    assert noise == pytest.approx(sigma, rel=0.15)
    assert 2.0 < cut <= 50.0
    assert (cut > cut_other) if sigma < 1 else (cut < cut_other)


def test_residual_analysis_refuses_samples_too_slow_for_it():
    t = np.arange(40) * 0.1  # 10 Hz: the cutoffs it tries would end at 1 Hz
    ang = np.column_stack([-90 + 10 * t, 150 - 5 * t**2, -100 - 8 * t**2])
    with pytest.raises(kin.KinematicsError, match="too slow for the residual analysis.*golfer.cutoff_hz"):
        kin.fit(t, ang, 0.0, 6, start="file")
