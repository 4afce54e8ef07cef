"""Side-by-side: a speed run's best swing against the paper's reported figures (MODEL_NOTES table).

Usage: python experiments/compare_paper.py runs/paper/best.json   (prints a Markdown table)
"""

import json
import sys

PAPER = [  # (label, paper value, how to read ours from best.json)
    ("Gx clubhead speed at impact (m/s)", "41.9", lambda r: r["clubhead_velocity_mps"][0]),
    ("Gy at impact (m/s)", "-7.2 (inside-out)", lambda r: r["clubhead_velocity_mps"][1]),
    ("Gz at impact (m/s)", "+6.1 (upward)", lambda r: r["clubhead_velocity_mps"][2]),
    ("time of impact (s)", "not stated", lambda r: r["impact_time_s"]),
    ("peak torque torso (N m)", "136", lambda r: r["peak_torque_nm"]["torso"]),
    ("peak torque shoulder (N m)", "85", lambda r: r["peak_torque_nm"]["shoulder"]),
    ("swing plane max (deg)", "165", lambda r: r["swing_plane_deg"]["max"]),
    ("swing plane at impact (deg)", "130", lambda r: r["swing_plane_deg"]["at_impact"]),
    ("toe-up max (cm)", "7.3 (early)", lambda r: r["shaft_deflection_cm"]["toe_max"]),
    ("toe at impact (cm)", "-2.1", lambda r: r["shaft_deflection_cm"]["toe_at_impact"]),
    ("lag max (cm)", "-4.0 (0.04 s before impact)", lambda r: r["shaft_deflection_cm"]["lead_lag_min"]),
    ("lead at impact (cm)", "+4.0", lambda r: r["shaft_deflection_cm"]["lead_at_impact"]),
    ("face angle at impact (deg, open +)", "square (penalised)", lambda r: r["face_angle_deg"]),
    ("dynamic loft (deg)", "not reported", lambda r: r["dynamic_loft_deg"]),
]


def main(path: str) -> None:
    best = json.load(open(path))
    r, v = best["report"], best["variables"]
    print("| quantity | paper | swing_mjx |")
    print("|---|---|---|")
    for label, paper, get in PAPER:
        val = get(r)
        print(
            f"| {label} | {paper} | {val:.2f} |"
            if isinstance(val, float)
            else f"| {label} | {paper} | {val} |"
        )
    ons = ", ".join(f"{j} {v['onset_' + j]:.3f}" for j in ("torso", "shoulder", "wrist", "arm"))
    offs = ", ".join(
        f"{j} {v['onset_' + j] + v['duration_' + j]:.3f}" for j in ("torso", "shoulder", "wrist", "arm")
    )
    print(f"| onsets (s) | torso 0, shoulder 0.07, wrist 0.16, arm 0.17 | {ons} |")
    print(f"| switch-offs (s) | torso, shoulder, arm on to impact; wrist short | {offs} |")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "runs/paper/best.json")
