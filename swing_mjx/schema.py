"""The config's schema: one frozen, typed section per TOML table, whose fields carry their default,
unit, allowed values (`Rule`) and source, the single source of truth for keys, types, units and
defaults; `ConfigError` is the one-line error for a value the schema does not allow. Reading,
checking and writing TOML is the loader's (config.py), which every module imports the sections
from. Table 1 and Table 2 values are from MacKenzie & Sprigings (2009), Sports Engineering
11:165-175, converted to SI.
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any


class OneLineError(ValueError):
    """An input error whose message is one line: a line break or other control character in the
    input it quotes is shown escaped (`\\n`), so the error stays the one line a user reads."""

    def __init__(self, message: object):
        text = str(message)
        super().__init__("".join(c if c.isprintable() else repr(c)[1:-1] for c in text))


class ConfigError(OneLineError):
    """A bad config key or value; the message is one line naming the key and the value."""


@dataclass(frozen=True)
class Rule:
    """A value's range or choices: `test(value)`, and what it allows as an error names it."""

    test: Any
    allows: str
    choices: bool = False  # it names the allowed values themselves: no unit beside them

    def __call__(self, value: Any) -> bool:
        return bool(self.test(value))


def _at_least(lo: float) -> Rule:
    return Rule(lambda v: v >= lo, f"at least {lo:g}")


_pos = Rule(lambda x: x > 0, "greater than 0")
_nonneg = _at_least(0)
_all_pos = Rule(lambda v: all(x > 0 for x in v), "every element greater than 0")
_all_nonneg = Rule(lambda v: min(v) >= 0, "every element at least 0")
_fraction = Rule(lambda v: 0 < v <= 1, "greater than 0 and at most 1")


def _one_of(*options: Any) -> Rule:
    return Rule(lambda v: v in options, "one of " + ", ".join(str(o) for o in options), choices=True)


def _in(lo: float, hi: float) -> Rule:
    return Rule(lambda v: lo <= v <= hi, f"from {lo:g} to {hi:g}")


def _f(
    default: Any,
    unit: str,
    check=None,
    of: type | None = None,
    source: str | None = None,
    record: bool = False,
) -> Any:
    """A config field: its default (lists become tuples), unit and range check; `of=str` for a
    list of strings whose default is empty; `source`: where a physical constant's value comes from
    (`config --list` shows it beside the unit); `record`: the default is the config of record's
    (`_r`)."""
    if isinstance(default, list):
        default = tuple(default)
    meta = {"unit": unit, "check": check, "of": of, "source": source, "record": record}
    return field(default=default, metadata=meta)


_held = Rule(
    lambda v: len(v) in (0, 4) and all(x >= 0 or x == -1 for x in v),
    "[] or four values, each at least 0 (held) or -1 (searched)",
)


def _u(unit: str, check=None, source: str | None = None) -> Any:
    """A config field whose default its section's owner sets (segments, generators)."""
    return field(metadata={"unit": unit, "check": check, "source": source})


# The config of record: the default's research choices (the reading of the open geometry and its
# optimum, the search and its step, the wrist's stops, the shaft's fit, the muscle law's open
# forms). Each is an `_r` field, whose default is read from it, not written here; every other
# default is the paper's constant or a neutral setting. It is configs/paper.toml, in the package
# as paper.toml; a research result changes that file, not the code.
RECORD = Path(__file__).with_name("paper.toml")
_RECORDED = tomllib.loads(RECORD.read_text())


def _r(key: str, unit: str, check=None, of: type | None = None) -> Any:
    """A research choice (`key`: "section.name"): a config field whose default is the config of
    record's value."""
    node: Any = _RECORDED
    for part in key.split("."):
        if not isinstance(node, dict) or part not in node:
            raise RuntimeError(
                f"the config of record '{RECORD}' has no '{key}': every research choice is set there"
            )
        node = node[part]
    return _f(node, unit, check, of, record=True)


PAPER_TABLE_1 = "MacKenzie & Sprigings 2009, Table 1"
PAPER_TABLE_2 = "MacKenzie & Sprigings 2009, Table 2"
SMITS_SMITH = "Smits & Smith 1994 (Science and Golf II)"
BEARMAN_HARVEY = "Bearman & Harvey 1976 (Aeronaut Q 27:112), figs. 7-8"
AERO = ("bearman_harvey_1976", "smits_smith_1994")  # ball/aero.py: the published lift and drag sets


def _sub(factory) -> Any:
    return field(default_factory=factory)


@dataclass(frozen=True)
class Segment:
    """Table 2: mass, length, centre of mass and principal inertias of one segment."""

    mass: float = _u("kg", _pos, PAPER_TABLE_2)
    length: float = _u("m", _pos, PAPER_TABLE_2)
    cm: tuple[float, float, float] = _u("m", source=PAPER_TABLE_2)
    inertia: tuple[float, float, float] = _u("kg m^2", _all_pos, PAPER_TABLE_2)


@dataclass(frozen=True)
class Segments:
    # Table 2 (cm and kg cm^2 -> SI)
    torso: Segment = _sub(lambda: Segment(34.61, 0.400, (0.0, 0.0, 0.0), (0.3655, 0.3655, 0.3655)))
    arm: Segment = _sub(lambda: Segment(3.431, 0.600, (0.0, 0.0, 0.261), (0.1076, 0.1096, 0.005806)))
    club_proximal: Segment = _sub(
        lambda: Segment(0.534, 0.300, (0.0, 0.0, 0.056), (0.001181, 0.001181, 0.0006287))
    )
    club_mid1: Segment = _sub(
        lambda: Segment(0.021, 0.300, (0.0, 0.0, 0.149), (0.0001579, 0.0001579, 0.0000009))
    )
    club_mid2: Segment = _sub(
        lambda: Segment(0.020, 0.300, (0.0, 0.0, 0.149), (0.0001509, 0.0001509, 0.0000005))
    )
    club_distal: Segment = _sub(
        lambda: Segment(0.213, 0.225, (0.052, 0.047, 0.217), (0.0006621, 0.0008792, 0.00042))
    )

    def of(self, name: str) -> Segment:
        return getattr(self, name)


@dataclass(frozen=True)
class Muscle:
    """Table 1: one torque generator."""

    tm: float = _u("N m", _nonneg, PAPER_TABLE_1)
    tau_act: float = _u("s", _pos, PAPER_TABLE_1)
    tau_deact: float = _u("s", _pos, PAPER_TABLE_1)
    omega_max: float = _u("rad/s", _pos, PAPER_TABLE_1)
    gamma: float = _u("-", _pos, PAPER_TABLE_1)


@dataclass(frozen=True)
class Muscles:
    eccentric_max: float = _r("muscles.eccentric_max", "x Tm", _at_least(1.0))
    # the eccentric branch's shape below eccentric_max: the van Soest & Bobbert-like hyperbola, or
    # eq. 3 as printed (singular at -omega_max/Gamma) clipped at eccentric_max (muscles.py)
    eccentric_form: str = _r("muscles.eccentric_form", "hyperbola/printed", _one_of("hyperbola", "printed"))
    # eq. 2 after switch-off: "mixed" (tau_deact in its second term only: a generator off within
    # 14 ms still rises to 0.25 Tm) or "decay" (the level reached decays with tau_deact; muscles.py)
    deactivation: str = _r("muscles.deactivation", "mixed/decay", _one_of("mixed", "decay"))
    # every generator's tau_act multiplied (Table 1's 0.020 s at 1): the rate of torque development
    # that the sequel varied to make golfers of different speeds (configs/sequel.toml)
    tau_act_scale: float = _f(1.0, "x tau_act", _pos)
    torso: Muscle = _sub(lambda: Muscle(200.0, 0.020, 0.040, 30.0, 3.0))
    shoulder: Muscle = _sub(lambda: Muscle(160.0, 0.020, 0.040, 30.0, 3.0))
    arm: Muscle = _sub(lambda: Muscle(60.0, 0.020, 0.040, 60.0, 3.0))
    wrist: Muscle = _sub(lambda: Muscle(90.0, 0.020, 0.040, 60.0, 3.0))

    def of(self, joint: str) -> Muscle:
        return getattr(self, joint)


@dataclass(frozen=True)
class Passive:
    # the wrist's anatomical range, on by default (docs/model.md, "The wrist's anatomical range"):
    # the radial end at the top's cock, held hard ...
    wrist_min_deg: float = _r("passive.wrist_min_deg", "deg")
    wrist_stop_stiffness: float = _r("passive.wrist_stop_stiffness", "N m/rad", _nonneg)
    wrist_stop_damping: float = _r("passive.wrist_stop_damping", "N m s/rad", _nonneg)
    # ... and the ulnar end 111.5 deg on (the dart-thrower's arc), cushioned
    wrist_max_deg: float = _r("passive.wrist_max_deg", "deg")
    wrist_max_stiffness: float = _r("passive.wrist_max_stiffness", "N m/rad", _nonneg)
    wrist_max_damping: float = _r("passive.wrist_max_damping", "N m s/rad", _nonneg)


@dataclass(frozen=True)
class GeometryChoices:
    """Every open choice of the paper's lost figures 1-3, with its whole range (docs/model.md)."""

    torso_tilt_deg: float = _f(30.0, "deg")
    shoulder_axis_pose: str = _r("geometry.shoulder_axis_pose", "top/address", _one_of("top", "address"))
    shoulder_axis_tilt_deg: float = _r("geometry.shoulder_axis_tilt_deg", "deg from vertical", _in(0, 180))
    shoulder_axis_azimuth_deg: float = _r(
        "geometry.shoulder_axis_azimuth_deg", "deg from +x toward +y", _in(-360, 360)
    )
    top_arm_elevation_deg: float = _r("geometry.top_arm_elevation_deg", "deg", _in(-90, 90))
    top_arm_azimuth_deg: float = _r("geometry.top_arm_azimuth_deg", "deg from +x toward +y", _in(-360, 360))
    # the hinge the text fixes: along the face normal at the address (docs/model.md)
    wrist_axis_pose: str = _r("geometry.wrist_axis_pose", "top/address", _one_of("top", "address"))
    wrist_axis_deg: float = _r(
        "geometry.wrist_axis_deg",
        "deg: top, about the arm from Sz; address, from the face normal",
        _in(-360, 360),
    )
    address_torso_deg: float = _r("geometry.address_torso_deg", "deg")
    address_q_arm_deg: float = _r(
        "geometry.address_q_arm_deg", "deg"
    )  # the text: "approximately 90 deg at a normal address"
    # the wrist cocked at the address, the same way as at the top (Q_Wrist = 180 minus this); 0 is
    # the club in line with the arm. The default's is what stands the club at a driver's 58 deg lie
    # with the sole flat (readings.cocked_for_lie; docs/model.md), to the digit the search was run on
    address_wrist_deg: float = _r("geometry.address_wrist_deg", "deg", _in(-60, 60))
    arm_rotation_sign: int = _r("geometry.arm_rotation_sign", "+1/-1", _one_of(1, -1))
    club_loft_deg: float = _f(10.5, "deg", _in(0, 60))
    ball_height: float = _f(0.03, "m")
    ball_offset: tuple[float, float, float] = _r("geometry.ball_offset", "m")


@dataclass(frozen=True)
class Initial:
    q_deg: tuple[float, float, float, float] = _f([0.0, 20.0, 0.0, 70.0], "deg")
    torso_speed: float = _f(-5.0, "rad/s")


@dataclass(frozen=True)
class Shaft:
    flex: str = _f("R", "L/A/R/S/X/rigid/custom", _one_of("L", "A", "R", "S", "X", "rigid", "custom"))
    cpm: float = _r("shaft.cpm", "cycles/min", _pos)
    # the named flexes' frequencies, L, A, R, S, X (butt clamped, head on)
    flex_cpm: tuple[float, ...] = _r("shaft.flex_cpm", "cycles/min", _all_pos)
    butt_tip_ratio: float = _r("shaft.butt_tip_ratio", "-", _at_least(1.0))
    damping_ratio: float = _r("shaft.damping_ratio", "-", _nonneg)
    # how much of the butt the fitter's clamp holds when the cpm is measured (shaft.py: about 13 cm,
    # a frequency analyser's 5 in); the model itself is clamped over its rigid Club_Proximal
    # (0.30 m), so 0.30 is no correction (experiments/2026-12-17_open_elements/README.md chose 0.13)
    clamp_length: float = _r("shaft.clamp_length", "m", _pos)


@dataclass(frozen=True)
class Sim:
    # the search's step (integrator at dt): the record's is chosen by ranking the members as the
    # report does (experiments/2026-12-16_step_ranking)
    dt: float = _r("sim.dt", "s", _pos)
    horizon: float = _f(0.40, "s", _pos)
    integrator: str = _r("sim.integrator", "euler/rk4/implicitfast", _one_of("euler", "rk4", "implicitfast"))
    gravity: float = _f(9.81, "m/s^2", _nonneg)
    # stop stepping once every member of a batch is past impact (and past the golfer reference's end)
    stop_at_impact: bool = _f(True, "true/false")
    chunk_steps: int = _f(25, "steps between stop checks", _at_least(1))
    # the CPU lowering of the batched evaluation (lowering.py): "auto" = on where jax runs on CPU
    lowering: str = _f("auto", "auto/on/off", _one_of("auto", "on", "off"))
    # the swing a command reports (simulate, the optimum of optimise/validate) is re-simulated on the
    # C engine in float64 at this accuracy (the record's: experiments/2026-12-16_integrator_accuracy); the search
    # runs at `integrator` and `dt`
    report_integrator: str = _r(
        "sim.report_integrator", "euler/rk4/implicitfast", _one_of("euler", "rk4", "implicitfast")
    )
    report_dt: float = _r("sim.report_dt", "s", _pos)

    @property
    def n_steps(self) -> int:
        return int(round(self.horizon / self.dt))


@dataclass(frozen=True)
class TimingSection:
    """[timing]: the config's own member, the swing `simulate` runs (controls.Timing is the traced
    onsets and durations a search varies)."""

    # onset s, duration s per generator (torso, shoulder, arm, wrist): the record's is the default
    # problem's speed optimum (configs/paper.toml says whose); the paper's onsets: 0, 0.07, 0.17, 0.16 s
    onset: tuple[float, float, float, float] = _r("timing.onset", "s", _all_nonneg)
    duration: tuple[float, float, float, float] = _r("timing.duration", "s", _all_nonneg)
    tm_scale: float = _f(1.0, "-", _pos)
    omega_scale: float = _f(1.0, "-", _pos)


@dataclass(frozen=True)
class Camera:
    # the paper's camera: 5.1 m away horizontally, 5.5 m up, looking at the swing
    distance: float = _f(5.1, "m", _pos)
    height: float = _f(5.5, "m")
    target: tuple[float, float, float] = _f([0.0, -0.4, 0.9], "m")


@dataclass(frozen=True)
class Penalty:
    no_impact: float = _f(50.0, "m/s", _nonneg)
    miss_per_m: float = _f(100.0, "m/s per m", _nonneg)
    miss_tolerance: float = _f(0.03, "m", _nonneg)
    face_per_deg: float = _f(1.0, "m/s per deg", _nonneg)
    face_tolerance_deg: float = _f(5.0, "deg", _nonneg)
    loft_per_deg: float = _f(1.0, "m/s per deg", _nonneg)
    loft_tolerance_deg: float = _f(6.0, "deg", _nonneg)
    lie_per_deg: float = _f(1.0, "m/s per deg", _nonneg)
    lie_tolerance_deg: float = _f(6.0, "deg", _nonneg)
    arm_torso_per_m: float = _f(100.0, "m/s per m", _nonneg)
    arm_torso_clearance: float = _f(0.10, "m", _nonneg)
    range_per_deg: float = _f(0.5, "m/s per deg", _nonneg)
    q_min_deg: tuple[float, float, float, float] = _f([-20.0, -10.0, -60.0, 40.0], "deg")
    q_max_deg: tuple[float, float, float, float] = _f([200.0, 150.0, 200.0, 200.0], "deg")


@dataclass(frozen=True)
class Ball:
    """The ball's launch from the clubhead at impact and its flight (ball/impact.py, ball/flight.py)."""

    # the Rules of Golf's ball: at most 45.93 g, at least 42.67 mm across
    mass: float = _f(0.04593, "kg", _pos, source="the Rules of Golf: at most 45.93 g")
    radius: float = _f(0.021335, "m", _pos, source="the Rules of Golf: at least 42.67 mm across")
    inertia_factor: float = _f(0.4, "I / (m r^2)", _pos, source="a uniform sphere")
    head_mass: float = _f(0.200, "kg", _pos, source="a driver head, 195-205 g")
    # the USGA's limit on a driver's COR, at its test speed (48.8 m/s, 109 mph); the ball's loss
    # with impact speed after Penner (2001, Am J Phys 69:563)
    cor: float = _f(0.83, "-", _in(0, 1), source="USGA's limit on a driver's COR")
    cor_speed: float = _f(48.8, "m/s", _pos, source="USGA's COR test speed, 109 mph")
    cor_slope: float = _f(0.0029, "per m/s", _nonneg, source="Penner 2001, Am J Phys 69:563")
    air_density: float = _f(1.204, "kg/m^3", _pos, source="dry air at 20 C and sea level")
    kinematic_viscosity: float = _f(1.516e-5, "m^2/s", _pos, source="air at 20 C")
    # the lift and drag (ball/aero.py): Bearman & Harvey's wind-tunnel table in airspeed and spin
    # rate, or Smits & Smith's (1994) fit in the spin ratio S = r omega / v alone,
    # C_D = cd0 + cd_spin S, C_L = cl_spin S^cl_exp (the four keys below are that fit's)
    aero: str = _f("bearman_harvey_1976", "one of " + ", ".join(AERO), _one_of(*AERO), source=BEARMAN_HARVEY)
    cd0: float = _f(0.24, "-", _nonneg, source=SMITS_SMITH)
    cd_spin: float = _f(0.18, "-", _nonneg, source=SMITS_SMITH)
    cl_spin: float = _f(0.54, "-", _nonneg, source=SMITS_SMITH)
    cl_exp: float = _f(0.4, "-", _pos, source=SMITS_SMITH)
    # spin decay d(omega)/dt = -spin_decay v omega (their 0.0004 per mph per s, in SI), for both sets
    spin_decay: float = _f(0.000895, "per m", _nonneg, source=SMITS_SMITH + ": 0.0004 per mph per s")
    flight_dt: float = _f(0.01, "s", _pos)
    flight_horizon: float = _f(14.0, "s", _pos)
    # the drive's line (objective `carry`): the carry along the target line, less offline_cost m for
    # each m the ball lands beyond the fairway's half-width from the line
    fairway_half_width: float = _f(16.0, "m", _pos, source="a 32 m fairway, within the common 30-35 m")
    offline_cost: float = _f(10.0, "m of carry per m beyond the fairway's edge", _nonneg)
    # the carry objective: carry minus this x the speed objective's penalties (m/s); the record's is
    # this flight's own slope of carry on clubhead speed (experiments/2026-12-17_carry_checks)
    carry_per_mps: float = _r("ball.carry_per_mps", "m of carry per m/s of penalty", _nonneg)


@dataclass(frozen=True)
class Optimiser:
    objective: str = _f("speed", "a name in objectives.OBJECTIVES")
    # the record's: CMA-ES restarted side by side over the whole budget (experiments/2026-12-17_strategies/README.md); configs
    # that replicate the paper's GA say strategy = "ga"
    strategy: str = _r("optimiser.strategy", "a name in strategies.STRATEGIES")
    # the record's: the C engine, measured faster on a CPU at the default's population (engines.py)
    engine: str = _r("optimiser.engine", "a name in engines.ENGINES")
    cma_sigma0: float = _r(
        "optimiser.cma_sigma0", "fraction of each variable's range (cmaes, restarts)", _fraction
    )
    # Hansen's TolX and TolFun (cmaes.py): a CMA-ES search has converged below these
    cma_tol_x: float = _r("optimiser.cma_tol_x", "fraction of each variable's range (cmaes, restarts)", _pos)
    cma_tol_fun: float = _r("optimiser.cma_tol_fun", "fitness units (cmaes, restarts)", _pos)
    # restarts.py: the population in restart_instances groups, one CMA-ES each; the run has
    # converged once restart_agree searches ended within restart_agree_tol of the best (0: never,
    # the whole budget runs)
    restart_instances: int = _r(
        "optimiser.restart_instances", "CMA-ES searches side by side (restarts)", _at_least(1)
    )
    restart_agree: int = _r(
        "optimiser.restart_agree", "searches (restarts; 0: off, the whole budget)", _nonneg
    )
    restart_agree_tol: float = _r("optimiser.restart_agree_tol", "fitness units (restarts)", _nonneg)
    # the run has converged once restart_stood searches begun after the best last rose by more than
    # restart_agree_tol have ended without raising it (0: never); experiments/2026-12-25_stop_rule
    restart_stood: int = _r("optimiser.restart_stood", "searches (restarts; 0: off)", _nonneg)
    # a search restarts once its best rose by no more than restart_agree_tol over this many
    # generations (0: only on Hansen's tests); experiments/2026-12-25_stop_rule
    restart_patience: int = _r("optimiser.restart_patience", "generations (restarts; 0: off)", _nonneg)
    # the odd groups restart at the best member seen, at this step (0: every restart uniform)
    restart_near_best_sigma: float = _r(
        "optimiser.restart_near_best_sigma", "fraction of each variable's range (restarts)", _in(0, 1)
    )
    # the GA's Spread test: converged once every variable's spread is below this (0: off, the
    # default, so the paper's GA runs its whole budget as it always has)
    ga_spread_tol: float = _f(0.0, "fraction of each variable's range (ga; 0: off)", _nonneg)
    population: int = _r("optimiser.population", "-", _at_least(4))
    generations: int = _r("optimiser.generations", "-", _at_least(1))
    elite: int = _f(4, "-", _nonneg)
    tournament: int = _f(3, "-", _at_least(1))
    crossover_rate: float = _f(0.9, "-", _in(0, 1))
    mutation_rate: float = _f(0.2, "-", _in(0, 1))
    mutation_decay: float = _f(2.0, "-", _nonneg)
    seed: int = _f(0, "-", _in(0, 2**32 - 1))
    checkpoint_every: int = _f(10, "generations", _at_least(1))
    # stop once the best has gained no more than plateau_tolerance over plateau_generations
    # generations (0: run every generation; the generation count stays the ceiling)
    # (the record's 0 for the restarts, whose best waits long between basins; experiments/2026-12-17_strategies/README.md
    # has the GA's)
    plateau_generations: int = _r("optimiser.plateau_generations", "generations", _nonneg)
    plateau_tolerance: float = _f(0.01, "fitness units", _nonneg)
    onset_bounds: tuple[float, float] = _f([0.0, 0.25], "s")
    # the four onsets held fixed (torso, shoulder, arm, wrist; [] = all searched, -1 = that one
    # searched): the paper's optimum has 0, 0.07, 0.17, 0.16 s (the test of a
    # reading in experiments/2026-12-17_open_elements/README.md), and "M_Torso being activated at t = 0 s" alone is [0, -1, -1, -1]
    onset_fixed: tuple[float, ...] = _f([], "s (-1: searched)", _held)
    duration_bounds: tuple[float, float] = _f([0.0, 0.40], "s")
    # the four durations held the same way (0: that generator off)
    duration_fixed: tuple[float, ...] = _f([], "s (-1: searched)", _held)
    tm_scale_bounds: tuple[float, float] = _f([0.7, 1.3], "-")
    omega_scale_bounds: tuple[float, float] = _f([0.7, 1.3], "-")
    # a polish of the search's best (polish.py): a local CMA-ES on the C engine, or Adam through MJX;
    # polish_steps is its generations (cmaes) or steps (adam), 0: off
    polish_method: str = _r("optimiser.polish_method", "cmaes/adam", _one_of("cmaes", "adam"))
    polish_steps: int = _r("optimiser.polish_steps", "-", _nonneg)
    polish_sigma: float = _r("optimiser.polish_sigma", "fraction of each variable's range (cmaes)", _fraction)
    polish_members: int = _r("optimiser.polish_members", "- (cmaes)", _at_least(4))
    # it stops where Hansen's tests hold for it (at cma_tol_fun, cma_tol_x), and with a patience once
    # its best rose by no more than cma_tol_fun over that many generations (0: off; a stall is no
    # sign of the end here: experiments/2026-12-25_stop_rule)
    polish_tests: bool = _r("optimiser.polish_tests", "true/false (cmaes)")
    polish_patience: int = _r("optimiser.polish_patience", "generations (cmaes; 0: off)", _nonneg)
    polish_lr: float = _f(0.002, "s (adam)", _pos)
    # the fitness as a golfer repeats the swing (jitter.py, beyond the paper): each member scored
    # as the mean over timing_jitter_samples draws of N(0, timing_jitter_ms) on its onsets and
    # durations (0: off, the paper's one swing)
    timing_jitter_ms: float = _f(0.0, "ms (0: off)", _in(0, 20))
    timing_jitter_samples: int = _f(8, "draws, in pairs of opposite sign", _in(1, 64))
    timing_jitter_seed: int = _f(0, "-", _in(0, 2**32 - 1))
    devices: int = _f(0, "0 = all host cores", _nonneg)


@dataclass(frozen=True)
class Golfer:
    # a path in a config file is relative to that file's folder (saved configs hold it absolute);
    # from --set, relative to the working directory
    csv: str = _f("", "path")
    # the low-pass filter's cutoff; 0: each angle's own, by residual analysis (the paper's way)
    cutoff_hz: float = _f(0.0, "Hz, 0 = residual analysis", _nonneg)
    poly_degree: int = _f(6, "-", _in(1, 12))
    # downswing start: "torso" = first torso rotation toward the target (the paper), "file" = t = 0
    start: str = _f("torso", "torso/file", _one_of("torso", "file"))


@dataclass(frozen=True)
class Sweep:
    flexes: tuple[str, ...] = _f(
        ["L", "A", "R", "S", "X", "rigid"],
        "L/A/R/S/X/rigid",
        Rule(
            lambda v: len(v) > 0 and all(f in ("L", "A", "R", "S", "X", "rigid") for f in v),
            "a non-empty list of L, A, R, S, X, rigid",
        ),
    )
    generations: int = _f(20, "-", _at_least(1))
    population: int = _f(128, "-", _at_least(4))
    # any config keys (sweeps/points.py): grid axes "KEY=V1,V2,..." run as a Cartesian product,
    # crossed with points "KEY=V KEY=V ..." whose keys move together; both empty: a grid over
    # `flexes`
    grid: tuple[str, ...] = _f([], "KEY=V1,V2,...", of=str)
    points: tuple[str, ...] = _f([], "KEY=V KEY=V ...", of=str)


@dataclass(frozen=True)
class Config:
    segments: Segments = _sub(Segments)
    muscles: Muscles = _sub(Muscles)
    passive: Passive = _sub(Passive)
    geometry: GeometryChoices = _sub(GeometryChoices)
    initial: Initial = _sub(Initial)
    shaft: Shaft = _sub(Shaft)
    sim: Sim = _sub(Sim)
    timing: TimingSection = _sub(TimingSection)
    camera: Camera = _sub(Camera)
    penalty: Penalty = _sub(Penalty)
    ball: Ball = _sub(Ball)
    optimiser: Optimiser = _sub(Optimiser)
    golfer: Golfer = _sub(Golfer)
    sweep: Sweep = _sub(Sweep)
