"""The model's four-segment lumped shaft against a reference beam of the same EI profile and head.

    python experiments/2026-12-25_release/shaft_beam.py --out experiments/2026-12-25_release/shaft_beam.json

The reference is a continuous Euler-Bernoulli shaft: bending stiffness falling linearly from
`butt_tip_ratio` x EI_tip at the butt to EI_tip at the clubhead point (the profile shaft.py's clamp
correction assumes), the shaft's own mass per metre (Club_Mid1's and Club_Mid2's), flexible up to
the hosel and carrying the model's head there (Club_Distal less its piece of shaft, its CM where
the model puts it). EI_tip is set so that, clamped at the fitter's 13 cm, the reference rings at the
flex's cpm: it is the shaft a fitter measured. Then, both clamped at the model's rigid butt (30 cm):

* the static tip stiffness (a force at the clubhead point across the shaft), on both axes;
* the first two bending modes on both axes: the reference by cubic Hermite finite elements
  (numpy), and by a MuJoCo chain of `--links` hinged links that stands for it in the replay (its
  modes say how well it does);
* the default swing's grip motion replayed into both: Club_Proximal's recorded pose, velocity and
  acceleration prescribed, the shaft's joints integrated under gravity and the grip's motion
  (implicit in the springs and dampers, `--substeps` per report step). The model's own club, replayed so, gives back
  the full swing's recorded deflections, which checks the replay; the reference gives what a
  continuous shaft would do with the same hands.

The swing is the config's `[timing]` (or `--genes` from a best.json), re-simulated at the report's
step on the C engine.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import mujoco
import numpy as np

from swing_mjx import config
from swing_mjx.evaluation import analysis
from swing_mjx.physics import club, controls, model, shaft
from swing_mjx.physics.simulate import COL
from swing_mjx.search import problem

FITTER_CLAMP = 0.13  # m


# ---- the reference beam ------------------------------------------------------------------------


def layout(cfg: config.Config) -> dict:
    """Lengths along the shaft from the butt (m), the shaft's mass per metre, the head."""
    seg = cfg.segments
    s_joint = np.cumsum([seg.club_proximal.length, seg.club_mid1.length, seg.club_mid2.length])
    head_cm = np.asarray(seg.club_distal.cm)
    tip = s_joint[-1] + head_cm[2]  # the clubhead point: the shaft line at the head's CM depth
    mu = (seg.club_mid1.mass + seg.club_mid2.mass) / (seg.club_mid1.length + seg.club_mid2.length)
    hosel = s_joint[-1] + 0.8 * seg.club_distal.length  # where the shaft enters the head
    piece = mu * (hosel - s_joint[-1])
    return {
        "s_joint": s_joint,
        "tip": float(tip),
        "hosel": float(hosel),
        "mu": float(mu),
        "head_mass": float(seg.club_distal.mass - piece),
        "head_cm": head_cm - [0.0, 0.0, hosel - s_joint[-1]],  # from the hosel, in the head's frame
        "head_inertia": np.asarray(seg.club_distal.inertia),
        "ratio": float(cfg.shaft.butt_tip_ratio),
    }


def ei(lay: dict, s: np.ndarray, ei_tip: float) -> np.ndarray:
    r = lay["ratio"]
    return ei_tip * (r - (r - 1.0) * np.asarray(s) / lay["tip"])


def fe_matrices(lay: dict, clamp: float, ei_tip: float, axis: int, n_el: int = 60):
    """Planar Hermite beam from `clamp` to the hosel with the head on its last node: (K, M), the
    clamped node removed. `axis` 0 bends about the shaft's x (lead/lag), 1 about its y (toe)."""
    nodes = np.linspace(clamp, lay["hosel"], n_el + 1)
    n = 2 * (n_el + 1)
    K, M = np.zeros((n, n)), np.zeros((n, n))
    for e in range(n_el):
        h = nodes[e + 1] - nodes[e]
        EI = float(ei(lay, 0.5 * (nodes[e] + nodes[e + 1]), ei_tip))
        k = (
            EI
            / h**3
            * np.array(
                [
                    [12, 6 * h, -12, 6 * h],
                    [6 * h, 4 * h * h, -6 * h, 2 * h * h],
                    [-12, -6 * h, 12, -6 * h],
                    [6 * h, 2 * h * h, -6 * h, 4 * h * h],
                ]
            )
        )
        m = (
            lay["mu"]
            * h
            / 420
            * np.array(
                [
                    [156, 22 * h, 54, -13 * h],
                    [22 * h, 4 * h * h, 13 * h, -3 * h * h],
                    [54, 13 * h, 156, -22 * h],
                    [-13 * h, -3 * h * h, -22 * h, 4 * h * h],
                ]
            )
        )
        i = slice(2 * e, 2 * e + 4)
        K[i, i] += k
        M[i, i] += m
    a = lay["head_cm"][2]  # the head's CM beyond the hosel, along the shaft
    d = lay["head_cm"][1 - axis]  # its offset across the shaft in the bending plane
    mh, ih = lay["head_mass"], lay["head_inertia"][axis]
    M[-2:, -2:] += np.array([[mh, mh * a], [mh * a, ih + mh * (a * a + d * d)]])
    return K[2:, 2:], M[2:, 2:]


def fe_modes_hz(lay, clamp, ei_tip, axis) -> np.ndarray:
    K, M = fe_matrices(lay, clamp, ei_tip, axis)
    w2 = np.sort(np.real(np.linalg.eigvals(np.linalg.solve(M, K))))
    return np.sqrt(w2) / (2 * np.pi)


def fe_tip_stiffness(lay, clamp, ei_tip, axis) -> float:
    """N/m: a force at the clubhead point across the shaft over the point's deflection."""
    K, _ = fe_matrices(lay, clamp, ei_tip, axis)
    arm = lay["tip"] - lay["hosel"]
    f = np.zeros(len(K))
    f[-2], f[-1] = 1.0, arm  # the force at the tip point: a force and a moment at the hosel
    u = np.linalg.solve(K, f)
    return float(1.0 / (u[-2] + arm * u[-1]))


def tuned_ei_tip(lay: dict, cpm: float) -> float:
    """EI_tip (N m^2) at which the reference clamped at the fitter's clamp rings at `cpm` (the lower
    of its two axes' first modes: a frequency meter reads the softer plane)."""
    f1 = min(fe_modes_hz(lay, FITTER_CLAMP, 1.0, ax)[0] for ax in (0, 1))
    return float((cpm / 60.0 / f1) ** 2)


# ---- MuJoCo chains: the model's club and the reference's stand-in --------------------------------


def _body(name, pos_z, mass, cm, inertia, joints, inner) -> str:
    ine = f'<inertial pos="{club.vec(cm)}" mass="{mass:.9g}" diaginertia="{club.vec(inertia)}"/>'
    return f'<body name="{name}" pos="0 0 {pos_z:.9g}">{joints}{ine}{inner}</body>'


def _joints(i: int, k: float, c: float) -> str:
    return "".join(
        f'<joint name="b{i}{a}" type="hinge" axis="{v}" stiffness="{k:.9g}" damping="{c:.9g}"/>'
        for a, v in (("x", "1 0 0"), ("y", "0 1 0"))
    )


def beam_chain_xml(cfg: config.Config, lay: dict, ei_tip: float, links: int, free: bool) -> str:
    """The reference as `links` hinged links from the model's rigid butt to the hosel, each joint
    at its link's start, s_j = clamp + (j + 1/2) ds, with k = EI(s_j) / ds (the midpoint rule of the
    beam's compliance), then the head at the hosel (its CM where the model's is)."""
    clamp = lay["s_joint"][0]
    ds = (lay["hosel"] - clamp) / links
    k = ei(lay, joint_positions(lay, links), ei_tip) / ds
    head = lay["head_cm"]
    ine = f'<inertial pos="{club.vec(head)}" mass="{lay["head_mass"]:.9g}" diaginertia="{club.vec(lay["head_inertia"])}"/>'
    inner = f'<body name="head" pos="0 0 {ds / 2:.9g}">{ine}</body>'
    for i in reversed(range(links)):
        length = ds / 2 if i == links - 1 else ds
        m = lay["mu"] * length
        inertia = [m * length**2 / 12, m * length**2 / 12, 1e-9]
        pos = clamp + ds / 2 if i == 0 else ds
        inner = _body(f"l{i}", pos, m, [0, 0, length / 2], inertia, _joints(i, k[i], 0.0), inner)
    return _wrap(cfg, inner, free)


def joint_positions(lay: dict, links: int) -> np.ndarray:
    clamp = lay["s_joint"][0]
    return clamp + (np.arange(links) + 0.5) * (lay["hosel"] - clamp) / links


def model_club_xml(cfg: config.Config, free: bool) -> str:
    return _wrap(cfg, club.shaft_bodies(cfg.segments), free)


def _wrap(cfg: config.Config, inner: str, free: bool) -> str:
    grip = club.inertial(cfg.segments.club_proximal)
    g = cfg.sim.gravity if free else 0.0
    root = '<freejoint name="grip"/>' if free else ""
    return f"""<mujoco><option gravity="0 0 {-g}" timestep="1e-5"><flag contact="disable"/></option>
  <worldbody><body name="club_proximal">{root}{grip}{inner}</body></worldbody></mujoco>"""


def set_damping(m: mujoco.MjModel, zeta: float) -> None:
    """Stiffness-proportional damping giving the first mode `zeta`, as shaft.py does."""
    hinges = [j for j in range(m.njnt) if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE]
    w1 = chain_modes(m)[0] * 2 * np.pi
    for j in hinges:
        m.dof_damping[m.jnt_dofadr[j]] = 2 * zeta / w1 * m.jnt_stiffness[j]


def chain_modes(m: mujoco.MjModel) -> np.ndarray:
    """Hz, ascending, of the chain clamped at its grip (gravity off), straight."""
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    M = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, M, d.qM)
    hinge = np.array([m.jnt_dofadr[j] for j in range(m.njnt) if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE])
    jnt = np.array([j for j in range(m.njnt) if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE])
    Ms = M[np.ix_(hinge, hinge)]
    w2 = np.real(np.linalg.eigvals(np.linalg.solve(Ms, np.diag(m.jnt_stiffness[jnt]))))
    return np.sqrt(np.sort(w2)) / (2 * np.pi)


def chain_tip_stiffness(m: mujoco.MjModel, s_joints: np.ndarray, tip: float, axis: int) -> float:
    """N/m at the clubhead point: the joints of one axis in series, a rigid link between them."""
    jnt = [j for j in range(m.njnt) if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE][axis::2]
    k = m.jnt_stiffness[jnt]
    return float(1.0 / np.sum((tip - s_joints) ** 2 / k))


# ---- the replay ------------------------------------------------------------------------------------


def grip_motion(built: model.Built, qpos: np.ndarray, qvel: np.ndarray, dt: float) -> dict:
    """Club_Proximal's pose (position, quaternion), free-joint velocity (world linear, local angular)
    and its time derivative at every stored step of the swing."""
    m, d = built.mj, mujoco.MjData(built.mj)
    b = m.body("club_proximal").id
    n = len(qpos)
    pos, quat, vel = np.zeros((n, 3)), np.zeros((n, 4)), np.zeros((n, 6))
    res = np.zeros(6)
    for k in range(n):
        d.qpos[:], d.qvel[:] = qpos[k], qvel[k]
        mujoco.mj_forward(m, d)
        pos[k], quat[k] = d.xpos[b], d.xquat[b]
        mujoco.mj_objectVelocity(
            m, d, mujoco.mjtObj.mjOBJ_XBODY, b, res, 0
        )  # [omega, v] at its origin, world axes
        R = d.xmat[b].reshape(3, 3)
        vel[k, :3], vel[k, 3:] = res[3:], R.T @ res[:3]
    return {"pos": pos, "quat": quat, "vel": vel, "acc": np.gradient(vel, dt, axis=0)}


def replay(m: mujoco.MjModel, grip: dict, dt: float, n: int, substeps: int, tip_depth: float, tip_body: str):
    """The shaft's joints under the prescribed grip motion; the clubhead point's toe and lead
    deflections (m, figure 5's, from the grip's frame) at every stored step."""
    d = mujoco.MjData(m)
    base, sh = slice(0, 6), slice(6, m.nv)
    q, qd = np.zeros(m.nv - 6), np.zeros(m.nv - 6)
    M = np.zeros((m.nv, m.nv))
    tb, gb = m.body(tip_body).id, m.body("club_proximal").id
    out = np.zeros((n, 2))
    h = dt / substeps
    K, C = m.jnt_stiffness[1:], m.dof_damping[sh]  # the hinges after the free joint
    for k in range(n):
        for j in range(substeps):
            a = j / substeps
            kk = min(k + 1, n - 1)
            quat = (1 - a) * grip["quat"][k] + a * grip["quat"][kk]
            d.qpos[:3] = (1 - a) * grip["pos"][k] + a * grip["pos"][kk]
            d.qpos[3:7] = quat / np.linalg.norm(quat)
            d.qvel[base] = (1 - a) * grip["vel"][k] + a * grip["vel"][kk]
            acc = (1 - a) * grip["acc"][k] + a * grip["acc"][kk]
            d.qpos[7:], d.qvel[sh] = q, qd
            mujoco.mj_forward(m, d)
            if j == 0:
                out[k] = _deflection(d, tb, gb, tip_depth)
            mujoco.mj_fullM(m, M, d.qM)
            # the springs and dampers implicit (a stiff chain's high modes stay bounded):
            # (M + h C + h^2 K) qd' = M qd + h (f - K q), f the grip's and the bias's loads
            f = -d.qfrc_bias[sh] - M[sh, base] @ acc
            lhs = M[sh, sh] + h * np.diag(C) + h * h * np.diag(K)
            qd = np.linalg.solve(lhs, M[sh, sh] @ qd + h * (f - K * q))
            q = q + h * qd
    return out


def _deflection(d: mujoco.MjData, tip_body: int, grip_body: int, depth: float) -> np.ndarray:
    rd, rp = d.xmat[tip_body].reshape(3, 3), d.xmat[grip_body].reshape(3, 3)
    rc = d.xpos[tip_body] + rd[:, 2] * depth
    v = rc - d.xpos[grip_body]
    return np.array([v @ rp[:, 0], -(v @ rp[:, 1])])


# ---- the study -------------------------------------------------------------------------------------


def swing(cfg: config.Config, genes_file: str | None):
    """The swing re-simulated at the report's step: (built, rows, qpos, qvel, impact time)."""
    prob = problem.make_problem(cfg)
    member = analysis.config_member(prob)
    if genes_file:
        var = json.loads(Path(genes_file).read_text())["variables"]
        member = np.array([var[n] for n in prob.names], float)
    genes = controls.unravel(prob.objective.controls, member)
    rcfg = config.merge(cfg, {"sim": {"integrator": cfg.sim.report_integrator, "dt": cfg.sim.report_dt}})
    built = model.build(rcfg)
    rep, _, traj = analysis.native_swing(prob, genes, rcfg, built)
    rows, qpos, qvel = traj.rows, traj.qpos, traj.qvel
    if rep["impact_time_s"] is None:
        raise SystemExit(f"the swing has no impact ({rep['status']}): nothing to replay")
    return built, rows, qpos, qvel, float(rep["impact_time_s"])


def summary(series: np.ndarray, t: np.ndarray, t_imp: float) -> dict:
    k = int(np.searchsorted(t, t_imp))
    lead = series[:k, 1]
    i = int(np.argmin(lead))
    rate = np.gradient(series[:, 1], t)
    return {
        "toe_max_cm": 100 * float(series[:k, 0].max()),
        "toe_at_impact_cm": 100 * float(np.interp(t_imp, t, series[:, 0])),
        "lag_max_cm": 100 * float(lead[i]),
        "lag_max_before_impact_ms": 1000 * float(t_imp - t[i]),
        "lead_at_impact_cm": 100 * float(np.interp(t_imp, t, series[:, 1])),
        "kick_mps": float(np.interp(t_imp, t, rate)),
    }


def swing_args(ap: argparse.ArgumentParser) -> None:
    """The flags that choose the swing (`swing`): the config, its overrides and the genes."""
    ap.add_argument("--config", default="configs/paper.toml")
    ap.add_argument("--set", action="append", default=[], help="KEY=VALUE config override")
    ap.add_argument("--genes", help="a run's best.json whose variables the swing uses (default: [timing])")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    swing_args(ap)
    ap.add_argument("--links", type=int, default=12, help="links of the chain that stands for the reference")
    ap.add_argument("--substeps", type=int, default=20, help="replay steps per report step")
    ap.add_argument("--out", type=Path, help="write the result as JSON here")
    ap.add_argument("--plot", type=Path, help="draw the replayed deflections here (PNG)")
    a = ap.parse_args(argv)
    cfg = config.load(a.config, a.set)
    res = study(cfg, a.genes, a.links, a.substeps)
    text = json.dumps(res, indent=1)
    if a.out:
        a.out.write_text(text + "\n")
    if a.plot:
        plot(res["replay"], a.plot)
    print(text)
    return 0


def study(cfg: config.Config, genes_file, links: int, substeps: int) -> dict:
    lay = layout(cfg)
    cpm = shaft.target_cpm(cfg.shaft)
    ei_tip = tuned_ei_tip(lay, cpm)
    k, _, model_cpm = shaft.calibrate(cfg.shaft, cfg.segments)
    clamp = lay["s_joint"][0]
    mclub = mujoco.MjModel.from_xml_string(model_club_xml(cfg, free=False))
    mclub.jnt_stiffness[:] = k
    beam = mujoco.MjModel.from_xml_string(beam_chain_xml(cfg, lay, ei_tip, links, free=False))
    s_beam = joint_positions(lay, links)
    statics = {
        "ei_at_the_model_joints_nm2": {
            "model (k x 0.3 m)": [float(x) for x in k[::2] * cfg.segments.club_mid1.length],
            "reference": [float(x) for x in ei(lay, lay["s_joint"], ei_tip)],
        },
        "tip_stiffness_n_per_m": {
            ax: {
                "model": chain_tip_stiffness(mclub, lay["s_joint"], lay["tip"], i),
                "reference_fe": fe_tip_stiffness(lay, clamp, ei_tip, i),
                "reference_chain": chain_tip_stiffness(beam, s_beam, lay["tip"], i),
            }
            for i, ax in enumerate(("lead_lag", "toe"))
        },
        "modes_hz_clamped_at_the_model_butt": {
            "model (both axes, coupled)": [float(x) for x in chain_modes(mclub)[:4]],
            "reference_fe lead_lag": [float(x) for x in fe_modes_hz(lay, clamp, ei_tip, 0)[:2]],
            "reference_fe toe": [float(x) for x in fe_modes_hz(lay, clamp, ei_tip, 1)[:2]],
            "reference_chain (both axes, coupled)": [float(x) for x in chain_modes(beam)[:4]],
        },
        "cpm": {
            "flex": cpm,
            "model_at_its_clamp": model_cpm,
            "reference_at_the_fitter_clamp": 60
            * min(fe_modes_hz(lay, FITTER_CLAMP, ei_tip, ax)[0] for ax in (0, 1)),
            "reference_at_the_model_clamp": 60 * min(fe_modes_hz(lay, clamp, ei_tip, ax)[0] for ax in (0, 1)),
        },
        "ei_tip_nm2": ei_tip,
    }
    return {
        "layout": {k2: (v.tolist() if isinstance(v, np.ndarray) else v) for k2, v in lay.items()},
        "statics": statics,
        "replay": replays(cfg, lay, ei_tip, genes_file, links, substeps),
    }


def replays(cfg, lay, ei_tip, genes_file, links, substeps) -> dict:
    built, rows, qpos, qvel, t_imp = swing(cfg, genes_file)
    dt = float(built.mj.opt.timestep)
    t = rows[:, COL["t"]]
    n = int(np.searchsorted(t, t_imp)) + 5
    grip = grip_motion(built, qpos[:n], qvel[:n], dt)
    k, c, _ = shaft.calibrate(cfg.shaft, cfg.segments)
    mfree = mujoco.MjModel.from_xml_string(model_club_xml(cfg, free=True))
    mfree.jnt_stiffness[1:] = k
    mfree.dof_damping[6:] = c
    sm = replay(mfree, grip, dt, n, substeps, cfg.segments.club_distal.cm[2], "club_distal")
    bfree = mujoco.MjModel.from_xml_string(beam_chain_xml(cfg, lay, ei_tip, links, free=True))
    set_damping(bfree, cfg.shaft.damping_ratio)
    sb = replay(bfree, grip, dt, n, substeps, lay["tip"] - lay["hosel"], "head")
    rec = rows[:n][:, [COL["toe"], COL["lead"]]]
    every = max(1, int(round(0.002 / dt)))  # the series every 2 ms
    return {
        "impact_time_s": t_imp,
        "recorded": summary(rec, t[:n], t_imp),
        "model_replayed": summary(sm, t[:n], t_imp),
        "reference_replayed": summary(sb, t[:n], t_imp),
        "series_cm": {
            "t_s": t[:n:every].round(4).tolist(),
            **{
                f"{who}_{ax}": (100 * x[::every, i]).round(3).tolist()
                for who, x in (("recorded", rec), ("model", sm), ("reference", sb))
                for i, ax in enumerate(("toe", "lead"))
            },
        },
    }


def plot(rep: dict, path: Path) -> None:
    """Toe and lead/lag deflections through the swing: recorded, the model's club replayed and the
    reference replayed under the same grip motion."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ser = rep["series_cm"]
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.6), sharex=True)
    for ax, which in zip(axes, ("toe", "lead")):
        ax.plot(
            ser["t_s"], ser[f"recorded_{which}"], "k-", lw=2.5, alpha=0.35, label="the swing (4 segments)"
        )
        ax.plot(ser["t_s"], ser[f"model_{which}"], "k--", lw=1, label="4 segments, grip replayed")
        ax.plot(ser["t_s"], ser[f"reference_{which}"], "C3-", lw=1.2, label="continuous beam, grip replayed")
        ax.axvline(rep["impact_time_s"], color="0.6", lw=0.8)
        ax.set_xlabel("time (s)")
        ax.set_ylabel(f"{'toe-up' if which == 'toe' else 'lead (+) / lag (-)'} (cm)")
        ax.axhline(0, color="0.8", lw=0.6)
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


if __name__ == "__main__":
    raise SystemExit(main())
