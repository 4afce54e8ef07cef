"""A run's page: `index.html` in its directory, to open in a browser or to share with the directory.

A run's page (`optimise`, `validate`, `simulate`) holds:
- the headline (status, Gx/Gy/Gz, fitness, checks passed);
- the paper's checks with value, range and pass or fail;
- the text report;
- every figure in the directory;
- the config (`config.toml`) and the provenance (`provenance.json`).

A sweep's page holds its table (the headline columns; `sweep.csv` has them all), its figures, the
config and the provenance. Images are linked by their names in the directory, not embedded. A
script on the page counts the images that loaded into `data-images` on `<body>` ("loaded/total"),
which the tests read in headless Chromium. Nothing is fetched from outside the directory.
"""

from __future__ import annotations

import html
import json
from pathlib import Path

from .. import rundir
from . import report

_STYLE = """
body { font-family: sans-serif; margin: 2em auto; max-width: 1100px; color: #222; }
table { border-collapse: collapse; font-size: 0.9em; }
td, th { border: 1px solid #ccc; padding: 2px 8px; text-align: right; }
th { background: #eee; }
td.pass { background: #d8f0d8; } td.fail { background: #f6d5d5; }
pre { background: #f6f6f6; padding: 1em; overflow-x: auto; font-size: 0.85em; }
figure { display: inline-block; margin: 0.5em; } figure img { max-width: 520px; border: 1px solid #ddd; }
"""
_SCRIPT = """
window.addEventListener('load', function () {
  var imgs = Array.prototype.slice.call(document.images);
  var ok = imgs.filter(function (i) { return i.complete && i.naturalWidth > 0; }).length;
  document.body.setAttribute('data-images', ok + '/' + imgs.length);
});
"""


def _esc(x) -> str:
    return html.escape(str(x))


def _fmt(v) -> str:
    if v is None:
        return "-"
    if isinstance(v, float):
        return f"{v:.4g}"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_fmt(x) for x in v) + "]"
    return str(v)


def _page(title: str, body: list[str]) -> str:
    return (
        "<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'>"
        f"<title>{_esc(title)}</title><style>{_STYLE}</style><script>{_SCRIPT}</script></head>\n"
        f"<body data-images='pending'><h1>{_esc(title)}</h1>\n" + "\n".join(body) + "\n</body></html>\n"
    )


def _figures(paths: list[Path]) -> str:
    figs = [
        f"<figure><a href='{_esc(p.name)}'><img src='{_esc(p.name)}' alt='{_esc(p.stem)}'></a>"
        f"<figcaption>{_esc(p.stem)}</figcaption></figure>"
        for p in paths
    ]
    return "<h2>Figures</h2>\n" + "\n".join(figs)


def _files(run_dir: Path) -> list[str]:
    out = []
    rd = rundir.RunDir(run_dir)
    if rd.config.is_file():
        out.append("<h2>Config</h2><pre>" + _esc(rd.config.read_text()) + "</pre>")
    if rd.provenance.is_file():
        try:
            prov = json.dumps(json.loads(rd.provenance.read_text()), indent=2)
        except ValueError:
            prov = rd.provenance.read_text()
        out.append("<h2>Provenance</h2><pre>" + _esc(prov) + "</pre>")
    return out


def checks_table(rep: dict) -> str:
    """The paper's checks of a report as an HTML table (empty without checks)."""
    checks = rep.get("checks") or {}
    if not checks:
        return ""
    head = "<tr><th>check</th><th>value</th><th>range</th><th>unit</th><th>pass</th></tr>"
    rows = [
        f"<tr><td style='text-align:left'>{_esc(n)}</td><td>{_esc(_fmt(c.get('value')))}</td>"
        f"<td>{_esc(_fmt(c.get('range')))}</td><td>{_esc(c.get('unit', ''))}</td>"
        f"<td class='{'pass' if c.get('pass') else 'fail'}'>{'yes' if c.get('pass') else 'no'}</td></tr>"
        for n, c in checks.items()
    ]
    passed = rep.get("checks_passed", "")
    return f"<h2>The paper's checks ({_esc(passed)})</h2><table>{head}{''.join(rows)}</table>"


def run_page(run_dir: Path, result: dict, kind: str) -> Path:
    """`index.html` of an `optimise`/`validate` (`result` as in best.json) or `simulate` run
    (`result` = summary.json)."""
    rep = result["report"] if kind == "optimise" else result
    v = rep.get("clubhead_velocity_mps") or [None] * 3
    text = report.format_result(result) if kind == "optimise" else report.format_report(result)
    head = (
        f"<p><b>status</b> {_esc(rep.get('status'))} &nbsp; <b>Gx, Gy, Gz</b> "
        f"{', '.join(_esc(_fmt(x)) for x in v)} m/s &nbsp; <b>fitness</b> "
        f"{_esc(_fmt(rep.get('fitness')))} (the report's; the search's "
        f"{_esc(_fmt(result.get('fitness', rep.get('search_fitness'))))}) &nbsp; "
        f"<b>checks passed</b> {_esc(rep.get('checks_passed', '-'))}</p>"
    )
    body = [head, checks_table(rep), "<h2>Report</h2><pre>" + _esc(text) + "</pre>"]
    body.append(_figures(sorted(run_dir.glob("*.png"))))
    body += _files(run_dir)
    path = rundir.RunDir(run_dir).page
    path.write_text(_page(f"swing-mjx {kind}: {run_dir.name}", body))
    return path


SWEEP_COLUMNS = (
    "status",
    "fitness",
    "clubhead_velocity_mps.x",
    "clubhead_velocity_mps.y",
    "clubhead_velocity_mps.z",
    "dynamic_loft_deg",
    "face_angle_deg",
    "shaft_deflection_cm.toe_at_impact",
    "shaft_deflection_cm.lead_at_impact",
    "checks_passed",
)


def sweep_page(out: Path, rows: list[dict], keys: list[str], figs: list[Path]) -> Path:
    """`index.html` of a sweep: the headline columns of `sweep.csv`, the figures, config, provenance."""
    cols = ["point", *keys, *SWEEP_COLUMNS]
    head = "<tr>" + "".join(f"<th>{_esc(c)}</th>" for c in cols) + "</tr>"
    body_rows = "".join(
        "<tr>" + "".join(f"<td>{_esc(_fmt(r.get(c)))}</td>" for c in cols) + "</tr>" for r in rows
    )
    body = [
        f"<p>{len(rows)} points; every column in <a href='{rundir.SWEEP}'>{rundir.SWEEP}</a>, each point's result "
        "and config in points/.</p>",
        f"<table>{head}{body_rows}</table>",
        _figures(figs),
        *_files(out),
    ]
    path = rundir.RunDir(out).page
    path.write_text(_page(f"swing-mjx sweep: {out.name}", body))
    return path
