"""The ball (ball/): the impact worked by hand, its symmetries, a flight without air against the
parabola, published launches and carries, the carry objective, and `optimise configs/carry.toml`."""

import dataclasses
import json

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from swing_mjx import cli, config
from swing_mjx.measures import objectives
from swing_mjx.physics.ball import aero, flight, impact
from swing_mjx.physics.simulate import COL, NS, Summary

BC = config.Ball()
FLY_JIT = jax.jit(flight.fly, static_argnums=1)


def FLY(lc, bc=BC):  # noqa: N802
    return FLY_JIT(lc, bc)


def _launch(speed, angle_deg, rpm, direction_deg=0.0):
    a, d = np.radians(angle_deg), np.radians(direction_deg)
    u = speed * np.array([np.cos(a) * np.cos(d), np.cos(a) * np.sin(d), np.sin(a)])
    return impact.Launch(jnp.asarray(u), jnp.asarray([0.0, -rpm / impact.RPM, 0.0]))


def test_the_impact_by_hand_on_an_immovable_head():
    """M -> infinity and a constant COR: the normal speed (1 + e) V cos(loft), the tangential
    2/7 V sin(loft) down the face (a uniform sphere rolling), the spin 5/2 u_t / r."""
    bc = dataclasses.replace(BC, head_mass=1e9, cor_slope=0.0)
    lo = np.radians(12.0)
    lc = impact.launch(jnp.asarray([40.0, 0.0, 0.0]), impact.face_normal(0.0, 12.0), bc)
    n, t = np.array([np.cos(lo), 0, np.sin(lo)]), np.array([np.sin(lo), 0, -np.cos(lo)])
    u = np.asarray(lc.velocity)
    assert u @ n == pytest.approx(1.83 * 40 * np.cos(lo), rel=1e-5)
    assert u @ t == pytest.approx(2 / 7 * 40 * np.sin(lo), rel=1e-5)
    assert np.asarray(lc.spin) == pytest.approx([0.0, -2.5 * (u @ t) / bc.radius, 0.0], rel=1e-5, abs=1e-6)
    c = impact.conditions(lc)
    assert float(c["backspin_rpm"]) > 0 and float(c["sidespin_rpm"]) == pytest.approx(0.0, abs=1e-6)


def test_a_driver_at_50_mps_launches_near_published_figures():
    """50 m/s, square, 10.5 deg of loft: about 74-75 m/s of ball speed is what launch monitors show
    (smash 1.48-1.50). Our head is a free point mass at the USGA's COR limit (0.83 +- its 0.008
    test tolerance, heads 195-205 g: +-1 m/s), so 72.5-75.5. A driver launches below its loft
    (launch/loft about 0.8-0.9), with 2300-3300 rpm of backspin at this loft."""
    c = impact.conditions(impact.launch(jnp.asarray([50.0, 0.0, 0.0]), impact.face_normal(0.0, 10.5), BC))
    assert 72.5 <= float(c["ball_speed_mps"]) <= 75.5
    assert 0.75 * 10.5 <= float(c["launch_angle_deg"]) <= 0.95 * 10.5
    assert 2300 <= float(c["backspin_rpm"]) <= 3300


def test_an_open_face_starts_the_ball_its_way_and_curves_it_further():
    """A face open 4 deg (its normal toward -y) on a path straight at the target: the ball starts
    toward -y and its spin axis tilts so that it curves further toward -y (a fade/slice)."""
    lc = impact.launch(jnp.asarray([50.0, 0.0, 0.0]), impact.face_normal(4.0, 10.5), BC)
    c = impact.conditions(lc)
    assert float(c["launch_direction_deg"]) < 0 and float(c["sidespin_rpm"]) < 0
    # the axis's tilt is the side spin's share of the spin: tan(tilt) = sidespin / backspin
    tilt = np.degrees(np.arctan2(float(c["sidespin_rpm"]), float(c["backspin_rpm"])))
    assert float(c["spin_axis_deg"]) == pytest.approx(tilt, abs=1e-4) and tilt < 0
    fl = FLY(lc)
    straight_on = float(fl["carry_m"]) * np.tan(np.radians(float(c["launch_direction_deg"])))
    assert float(fl["lateral_m"]) < straight_on < 0
    # and a mirror image for a closed face
    m = FLY(impact.launch(jnp.asarray([50.0, 0.0, 0.0]), impact.face_normal(-4.0, 10.5), BC))
    assert float(m["lateral_m"]) == pytest.approx(-float(fl["lateral_m"]), rel=1e-4)


def test_a_flight_without_air_is_the_parabola():
    bc = dataclasses.replace(BC, air_density=1e-12)
    fl = FLY(_launch(30.0, 40.0, 3000.0), bc)
    g = 9.81
    assert float(fl["carry_m"]) == pytest.approx(30.0**2 * np.sin(np.radians(80.0)) / g, rel=1e-4)
    assert float(fl["apex_m"]) == pytest.approx((30.0 * np.sin(np.radians(40.0))) ** 2 / (2 * g), rel=1e-3)
    assert float(fl["landing_angle_deg"]) == pytest.approx(40.0, abs=0.05)
    assert float(fl["flight_time_s"]) == pytest.approx(2 * 30.0 * np.sin(np.radians(40.0)) / g, rel=1e-4)
    assert bool(fl["landed"]) and float(fl["lateral_m"]) == 0.0


# TrackMan's tour averages (driver): ball speed, launch, spin -> carry, apex and landing angle.
# PGA Tour: 167 mph, 10.9 deg, 2686 rpm -> 275 yd, apex 32 yd, landing 37 deg; LPGA: 140 mph,
# 13.2 deg, 2611 rpm -> 218 yd, apex 25 yd, landing 37 deg (docs/carry.md).
PUBLISHED = [
    ("PGA Tour", 74.66, 10.9, 2686.0, 251.5, 29.3, 37.0),
    ("LPGA", 62.59, 13.2, 2611.0, 199.3, 22.9, 37.0),
]


@pytest.mark.parametrize("name, speed, angle, rpm, carry, apex, landing", PUBLISHED)
def test_published_launches_fly_the_published_drive(name, speed, angle, rpm, carry, apex, landing):
    """The default aerodynamics (Bearman & Harvey's table) against the tour averages: apex within
    10 %, landing within 3 deg, carry within 5 % (the PGA Tour's is 4.8 % short: the 1976 ball has
    more drag than today's; docs/carry.md). Smits & Smith's fit, the other set, climbs 28-33 % too
    high, so the choice reaches the flight."""
    fl = FLY(_launch(speed, angle, rpm))
    assert bool(fl["landed"]) and 2000.0 <= float(fl["spin_rpm_min"]) and float(fl["airspeed_min_mps"]) > 13.7
    assert float(fl["carry_m"]) == pytest.approx(carry, rel=0.05)
    assert float(fl["apex_m"]) == pytest.approx(apex, rel=0.10)
    assert abs(float(fl["landing_angle_deg"]) - landing) < 3.0
    smits = FLY(_launch(speed, angle, rpm), dataclasses.replace(BC, aero="smits_smith_1994"))
    assert float(smits["apex_m"]) > 1.25 * apex


def test_the_wind_tunnel_table_is_read_at_its_points_and_held_at_its_edges():
    """At a tabulated speed and spin the coefficients are the table's; halfway between two speeds,
    the mean; beyond the table, its edge."""
    rad_s = lambda rpm: rpm / aero.RPM_PER_RAD_S  # noqa: E731
    cd, cl = aero.coefficients(jnp.asarray(71.9), jnp.asarray(rad_s(2600.0)), BC)
    assert (float(cd), float(cl)) == pytest.approx((0.2518, 0.1494), abs=1e-6)
    cd, _ = aero.coefficients(jnp.asarray((71.9 + 80.2) / 2), jnp.asarray(rad_s(2600.0)), BC)
    assert float(cd) == pytest.approx((0.2518 + 0.2511) / 2, abs=1e-6)
    low = aero.coefficients(jnp.asarray(200.0), jnp.asarray(rad_s(500.0)), BC)
    assert tuple(map(float, low)) == pytest.approx((0.2470, 0.1276), abs=1e-6)


def test_a_drive_off_the_fairway_loses_its_distance_past_the_edge():
    """On its line: the carry along the target line, less `offline_cost` m per m past the edge."""
    inside = {"downrange_m": jnp.asarray(240.0), "lateral_m": jnp.asarray(-15.0)}
    outside = {"downrange_m": jnp.asarray(240.0), "lateral_m": jnp.asarray(20.0)}
    assert float(objectives.on_line(inside, BC)) == pytest.approx(240.0)
    assert float(objectives.on_line(outside, BC)) == pytest.approx(
        240.0 - BC.offline_cost * (20.0 - BC.fairway_half_width)
    )


def _summary(v, face=0.0, loft=10.5, hit=True) -> Summary:
    at = np.zeros(NS)
    at[[COL["v_x"], COL["v_y"], COL["v_z"]]] = v
    at[COL["face"]], at[COL["loft"]], at[COL["loft_change"]] = face, loft, 0.0
    z = jnp.zeros(4)
    return Summary(
        impact=jnp.asarray(hit),
        at_impact=jnp.asarray(at),
        toe_max=jnp.asarray(0.0),
        lead_min=jnp.asarray(0.0),
        plane_max=jnp.asarray(150.0),
        torque_peak=z,
        q_min=jnp.asarray(np.radians([0.0, 0.0, 0.0, 90.0])),
        q_max=jnp.asarray(np.radians([90.0, 90.0, 90.0, 180.0])),
        chest_gap_min=jnp.asarray(1.0),
        ball_gap_min=jnp.asarray(0.0),
        rc_z_min=jnp.asarray(0.1),
        finite=jnp.asarray(True),
        sse=jnp.zeros(3),
        n_ref=jnp.asarray(0),
        t_start=jnp.asarray(0.0),
        ref_short=jnp.asarray(0.0),
    )


def test_the_carry_objective_is_the_flights_carry_minus_the_penalties():
    ball = jnp.asarray([0.0, 0.0, 0.0])
    pen = config.Penalty()
    s = _summary([50.0, 0.0, 0.0])
    lc = impact.launch(jnp.asarray([50.0, 0.0, 0.0]), impact.face_normal(0.0, 10.5), BC)
    f = float(objectives.score(objectives.CARRY, s, ball, pen, BC))
    p = float(sum(objectives.penalties(s, ball, pen).values()))
    assert f == pytest.approx(float(FLY(lc)["carry_m"]) - BC.carry_per_mps * p, rel=1e-5)
    assert float(objectives.score(objectives.CARRY, _summary([50.0, 0, 0], hit=False), ball, pen, BC)) < 0
    with pytest.raises(ValueError, match="needs the ball's settings"):
        objectives.score(objectives.CARRY, s, ball, pen)


def test_the_config_swing_under_carry_reports_its_ball_and_flight(tmp_path, capsys):
    """`simulate` (the C engine, no compile): the config's own swing, which hits, with its launch
    and flight in the report, the text and a figure."""
    out = tmp_path / "one"
    assert cli.main(["simulate", "configs/carry.toml", "--json", "--out", str(out)]) == 0
    rep = json.loads(capsys.readouterr().out)
    b = rep["ball"]
    assert rep["impact"] and rep["objective"] == "carry"
    for k in ("ball_speed_mps", "launch_angle_deg", "launch_direction_deg", "backspin_rpm", "sidespin_rpm"):
        assert np.isfinite(b[k])
    # the default's speed optimum (since 2026-12-22) strikes with 2.5 deg of dynamic loft, 8 under
    # the club's, so its ball flies low: 25 m in 0.45 s
    assert b["landed"] and b["carry_m"] > 10 and b["flight_time_s"] > 0.2 and np.isfinite(b["lateral_m"])
    past_edge = max(abs(b["lateral_m"]) - b["fairway_half_width_m"], 0.0)
    assert b["on_line_m"] == pytest.approx(b["downrange_m"] - BC.offline_cost * past_edge, abs=1e-3)
    assert rep["fitness"] == pytest.approx(
        b["on_line_m"] - BC.carry_per_mps * sum(rep["penalties"].values()), rel=1e-4
    )
    assert b["aero"] == "bearman_harvey_1976"
    assert (out / "ball_flight.png").is_file()
    page = (out / "index.html").read_text()
    assert "ball flight        carry" in page and "ball on its line" in page


def test_optimise_carry_runs_the_search_on_the_carry(tmp_path, capsys):
    from conftest import TINY

    out = tmp_path / "carry"
    rc = cli.main(
        ["optimise", "configs/carry.toml", "--out", str(out)] + sum([["--set", s] for s in TINY], [])
    )
    assert rc == 0, capsys.readouterr().err
    best = json.loads((out / "best.json").read_text())
    assert best["objective"] == "carry" and "ball" in best["report"] and np.isfinite(best["fitness"])
    # the search's own fitness (MJX) and the C engine's at the search's step: the same carry
    assert best["report"]["search"]["fitness"] == pytest.approx(best["fitness"])
    assert "m carry" in capsys.readouterr().out


def test_an_unknown_aerodynamics_set_is_one_line_naming_the_choices(capsys):
    assert cli.main(["simulate", "configs/carry.toml", "--set", 'ball.aero="lyu_2018"']) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "ball.aero" in err[0] and all(name in err[0] for name in config.AERO)
