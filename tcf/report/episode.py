"""``report.html``: one self-contained page per episode, built from what the run folder holds.

:func:`write_report` reads ``trace.json`` (the loop rewrites it after every iteration),
``summary.json`` (or, when the episode died before writing it, the summary the trace's
``meta`` carries), ``scene.yaml``, the pictures ``iter_NN.png`` and the animation
``episode.gif``, and writes ``report.html``: the summary on top, the animation, then one
``<section class="iteration">`` per iteration with the picture, the perceived objects, the
symbolic state in words, the plan, the backtracks and why, the action, its outcome and the
timings. Pictures are embedded (base64 data URIs), so the page opens from disk, alone, in
any browser. Whatever a record lacks (an iteration cut short by an error) is left out, and
the error is shown: the report of a failed episode holds everything the trace has.

Units: lengths in metres (the trace's), times wall-clock seconds unless called ``sim``.
"""

from __future__ import annotations

import base64
import html
import json
import logging
from pathlib import Path
from typing import Any, Iterable

log = logging.getLogger("tcf")

REPORT_FILE = "report.html"

#: Facts in words; ``{0}``.. are the fact's arguments.
FACT_WORDS = {
    "on": "{0} stands on {1}",
    "block_grasp": "{0} blocks grasping {1}",
    "block_push": "{0} blocks pushing {1} along {2}",
    "removed": "{0} is off the table",
}

STYLE = """
body{font-family:system-ui,-apple-system,Segoe UI,Roboto,sans-serif;margin:0 auto;max-width:1100px;padding:1em 1.5em;
color:#222;background:#fafafa}
h1{font-size:1.5em;margin-bottom:.2em}h2{font-size:1.2em;margin:.2em 0 .5em}h3{font-size:1em;margin:.8em 0 .3em}
table{border-collapse:collapse;margin:.3em 0;font-size:.9em}td,th{border:1px solid #ccc;padding:2px 7px;text-align:left}
th{background:#eee}section.iteration{background:#fff;border:1px solid #ddd;border-radius:6px;margin:1em 0;padding:.8em 1em}
.grid{display:flex;flex-wrap:wrap;gap:1.2em}.grid>div{flex:1 1 420px;min-width:0}img.pic{max-width:100%;border:1px solid #bbb}
.ok{color:#16723a;font-weight:600}.bad{color:#b3261e;font-weight:600}.warn{color:#a05a00;font-weight:600}
.sw{display:inline-block;width:.9em;height:.9em;border:1px solid #333;vertical-align:middle;margin-right:.3em}
code,.mono{font-family:ui-monospace,Menlo,Consolas,monospace;font-size:.88em}nav a{margin-right:.6em}
ul{margin:.2em 0;padding-left:1.3em}.err{background:#fdecea;border:1px solid #f5c2c0;padding:.4em .6em;border-radius:4px}
details{margin:.3em 0}summary{cursor:pointer;color:#345}
"""


def _e(value: Any) -> str:
    return html.escape(str(value), quote=True)


def _read_json(path: Path) -> Any:
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None


def data_uri(path: Path, mime: str) -> str | None:
    """``data:`` URI of the file ``path`` (None when it cannot be read)."""
    try:
        return f"data:{mime};base64," + base64.b64encode(path.read_bytes()).decode("ascii")
    except OSError:
        return None


def _table(rows: Iterable[tuple[Any, Any]], raw: bool = False) -> str:
    cells = "".join(f"<tr><th>{_e(k)}</th><td>{v if raw else _e(v)}</td></tr>" for k, v in rows)
    return f"<table>{cells}</table>"


def _grid(head: list[str], rows: list[list[Any]], raw_cols: Iterable[int] = ()) -> str:
    raw = set(raw_cols)
    out = "<table><tr>" + "".join(f"<th>{_e(h)}</th>" for h in head) + "</tr>"
    for row in rows:
        out += "<tr>" + "".join(f"<td>{c if i in raw else _e(c)}</td>" for i, c in enumerate(row)) + "</tr>"
    return out + "</table>"


def _fmt(value: Any, digits: int = 3) -> str:
    if isinstance(value, float):
        return f"{value:.{digits}f}"
    if isinstance(value, (list, tuple)):
        return "(" + ", ".join(_fmt(v, digits) for v in value) + ")"
    return "-" if value is None else str(value)


def fact_words(fact: str) -> str:
    """A PDDL fact ``(block_push o1 o0 dir2)`` in words (``o1 blocks pushing o0 along dir2``); the fact itself
    when its predicate has no words."""
    parts = fact.strip("() ").split()
    if not parts:
        return fact
    words = FACT_WORDS.get(parts[0])
    if words is None or words.count("{") != len(parts) - 1:
        return fact
    return words.format(*parts[1:])


def _colour_of(name: str) -> str:
    """The palette colour (CSS) of object ``oK``, as :mod:`tcf.drawing` draws it."""
    from tcf.drawing import PALETTE

    try:
        k = int(str(name).lstrip("o"))
    except ValueError:
        return "#888"
    r, g, b = PALETTE[k % len(PALETTE)]
    return f"rgb({r},{g},{b})"


def _status_class(status: str) -> str:
    return {"acted": "ok", "clear": "ok", "no_action": "warn"}.get(status, "bad")


def _summary_html(summary: dict[str, Any], meta: dict[str, Any], run_dir: Path) -> str:
    m = summary.get("metrics", {}) or {}
    cleared = summary.get("cleared")
    verdict = ("<span class='ok'>cleared</span>" if cleared else "<span class='bad'>not cleared</span>")
    actions = summary.get("actions") or {}
    rows: list[tuple[str, Any]] = [
        ("result", f"{verdict}: {_e(summary.get('stop_reason', '?'))}"
                   + (f" <span class='mono'>({_e(summary.get('stop_detail'))})</span>" if summary.get("stop_detail") else "")),
        ("scene", _e(f"{meta.get('scene', '?')}, seed {meta.get('seed', '?')}, {summary.get('objects_initial', meta.get('objects_initial', '?'))} objects")),
        ("in the bin / lost / left", _e(f"{summary.get('objects_removed', 0)} / {', '.join(summary.get('objects_lost') or []) or 'none'} / "
                                          f"{', '.join(summary.get('objects_left') or []) or 'none'}")),
        ("iterations", _e(summary.get("iterations", len(meta.get("iterations", []) or [])))),
        ("actions", _e(", ".join(f"{v} {k}" for k, v in actions.items()) or "none")),
        ("backtracks / replans", _e(f"{m.get('backtracks', summary.get('backtracks', 0))} / {m.get('replans', summary.get('replans', 0))}")),
        ("grasp success / action efficiency", _e(f"{_fmt(m.get('grasp_success_rate'), 2)} / {_fmt(m.get('action_efficiency'), 2)}")),
        ("strategy", _e(summary.get("strategy", ""))),
        ("backends", _e(", ".join(f"{k} {v}" for k, v in (meta.get("backends") or {}).items()))),
    ]
    times = summary.get("times") or {}
    if times:
        rows.append(("wall-clock s", _e(", ".join(f"{k} {float(v):.2f}" for k, v in times.items()))))
    if summary.get("sim_time"):
        rows.append(("simulated s", _e(f"{float(summary['sim_time']):.1f}")))
    if summary.get("faults"):
        rows.append(("faults injected", _e(", ".join(f"{k} {v}" for k, v in summary["faults"].items()))))
    for key, value in summary.items():  # maps other parts of tcf add (e.g. scene names to labels)
        if isinstance(value, dict) and key not in ("metrics", "actions", "times", "sim_times", "faults", "labels") and value:
            rows.append((key.replace("_", " "), _e(", ".join(f"{k}: {v}" for k, v in value.items()))))
    rows.append(("run folder", f"<span class='mono'>{_e(run_dir.resolve())}</span>"))
    out = _table(rows, raw=True)
    labels = summary.get("labels") or {}
    if labels and any(labels.values()):  # scene object -> its labels at each iteration (ground truth)
        n = max(len(v) for v in labels.values())
        grid = [[name, *(", ".join(per[i]) if i < len(per) and per[i] else "-" for i in range(n))]
                for name, per in labels.items()]
        out += ("<details><summary>which label each scene object had at each iteration</summary>"
                + _grid(["scene object", *(f"{i:02d}" for i in range(n))], grid) + "</details>")
    return out


def _objects_html(rec: dict[str, Any]) -> str:
    objs = rec.get("objects") or []
    if not objs:
        return "<p>no object on the table</p>"
    names = rec.get("scene_names") or {}
    rows = [[f"<span class='sw' style='background:{_colour_of(o.get('id'))}'></span>{_e(o.get('id'))}",
             names.get(o.get("id")) or "-", o.get("points"), _fmt(o.get("centroid")), _fmt(o.get("box_dims")),
             _fmt(o.get("top_height"))] for o in objs]
    return _grid(["object", "scene object", "points", "centroid [m]", "box [m]", "top [m]"], rows, raw_cols=[0])


def _state_html(rec: dict[str, Any]) -> str:
    facts = rec.get("facts") or []
    groups: dict[str, list[str]] = {}
    for f in facts:
        groups.setdefault(f.strip("() ").split()[0] if f.strip("() ") else "?", []).append(f)
    if not facts:
        return "<p>no relations: every object is free to grasp and push</p>"
    out = ""
    for pred in sorted(groups, key=lambda p: (p != "on", p != "block_grasp", p)):
        items = groups[pred]
        shown = "".join(f"<li>{_e(fact_words(f))}</li>" for f in items[:12])
        more = f"<li>... and {len(items) - 12} more</li>" if len(items) > 12 else ""
        out += f"<h3>{_e(pred)} ({len(items)})</h3><ul>{shown}{more}</ul>"
    out += ("<details><summary>all facts (PDDL)</summary><div class='mono'>"
            + "<br>".join(_e(f) for f in facts) + "</div></details>")
    return out


def _decision_html(rec: dict[str, Any]) -> str:
    d = rec.get("decision")
    out = ""
    plan = rec.get("plan") or (d or {}).get("plan")
    if plan:
        out += "<h3>plan</h3><ol class='mono'>" + "".join(f"<li>{_e(a)}</li>" for a in plan) + "</ol>"
    if d is None:
        return out
    out += f"<p>decision: <b>{_e(d.get('status'))}</b>{(': ' + _e(d.get('message'))) if d.get('message') else ''}</p>"
    backtracks = d.get("backtracks") or []
    if backtracks:
        rows = [[b.get("action"), b.get("failed_waypoint") or "-", b.get("reason") or "-", b.get("fact") or "-"] for b in backtracks]
        out += f"<h3>backtracks ({len(backtracks)})</h3>" + _grid(["infeasible action", "waypoint", "why", "fact added"], rows)
    if d.get("dropped"):
        reasons = d.get("drop_reasons") or {}
        out += "<h3>left out of the goal</h3><ul>" + "".join(
            f"<li>{_e(o)}: {_e(reasons.get(o, ''))}</li>" for o in d["dropped"]) + "</ul>"
    plans = d.get("plans") or []
    if len(plans) > 1:
        rows = [[k, p.get("status"), _fmt(p.get("cost"), 1), _fmt(p.get("time"), 3), " ".join(p.get("plan") or [])[:120]]
                for k, p in enumerate(plans)]
        out += f"<details><summary>{len(plans)} planner calls</summary>" + _grid(["#", "status", "cost", "s", "plan"], rows) + "</details>"
    for key in sorted(k for k in rec if k.endswith("_fallback") and isinstance(rec[k], dict)):
        first = rec[key].get("first_decision") or {}
        out += (f"<p>last resort <b>{_e(key.removesuffix('_fallback'))}</b> decided again after the first decision: "
                f"{_e(first.get('status'))} {_e(first.get('message') or '')}</p>")
    return out


def _outcome_html(rec: dict[str, Any]) -> str:
    o = rec.get("outcome")
    if not rec.get("action"):
        return ""
    out = f"<h3>action <span class='mono'>{_e(rec['action'])}</span></h3>"
    if not o:
        return out + "<p>no outcome recorded</p>"
    result = o.get("result", "?")
    cls = "ok" if result in ("in_bin", "moved", "pushed") else "warn"
    rows: list[tuple[str, Any]] = [("result", f"<span class='{cls}'>{_e(result)}</span>"),
                                   ("target (scene name)", _e(o.get("target")))]
    if o.get("distance") is not None:
        rows.append(("moved [m]", _e(_fmt(o.get("distance")))))
    if o.get("lost"):
        rows.append(("lost", f"<span class='bad'>{_e(', '.join(o['lost']))}</span>"))
    if o.get("others_moved"):
        rows.append(("others moved [m]", _e(", ".join(f"{k} {_fmt(v)}" for k, v in o["others_moved"].items()))))
    rows.append(("time", _e(f"{_fmt(o.get('time'), 2)} s wall-clock, {_fmt(o.get('sim_time'), 1)} s simulated")))
    out += _table(rows, raw=True)
    segs = o.get("trajectories") or []
    if segs:
        rows2 = [[s.get("segment"), "yes" if s.get("reached") else "no", _fmt(s.get("sim_time"), 2), s.get("message") or ""] for s in segs]
        out += f"<details><summary>{len(segs)} trajectory segments</summary>" + _grid(["segment", "reached", "sim s", "note"], rows2) + "</details>"
    return out


def _timings_html(rec: dict[str, Any]) -> str:
    t = rec.get("timings") or {}
    flat = [(k, v) for k, v in t.items() if isinstance(v, (int, float))]
    if not flat:
        return ""
    return "<h3>timings [s wall-clock]</h3>" + _grid(["step", "s"], [[k, f"{float(v):.3f}"] for k, v in flat])


def _truth_html(rec: dict[str, Any]) -> str:
    places = (rec.get("truth") or {}).get("places") or {}
    if not places:
        return ""
    return ("<details><summary>ground truth: where the scene's objects are</summary>"
            + _e(", ".join(f"{k}: {v}" for k, v in places.items())) + "</details>")


def iteration_html(rec: dict[str, Any], run_dir: Path) -> str:
    """One ``<section class="iteration">`` of the report for trace record ``rec``."""
    it = int(rec.get("iteration", 0))
    status = str(rec.get("status", "?"))
    pic = data_uri(run_dir / f"iter_{it:02d}.png", "image/png")
    picture = (f"<img class='pic' alt='iteration {it} camera picture' src='{pic}'>" if pic
               else "<p>no picture (output.images off, or the iteration ended before perception)</p>")
    err = f"<p class='err'>{_e(rec['error'])}</p>" if rec.get("error") else ""
    if rec.get("capture_failures"):
        err += "<p class='err'>capture failures: " + _e("; ".join(rec["capture_failures"])) + "</p>"
    faults = rec.get("faults")
    if faults:
        err += "<p class='warn'>faults: " + _e(json.dumps(faults, default=str)[:400]) + "</p>"
    ignored = rec.get("ignored_over_bin")
    extra = f"<p>ignored over the bin: {_e(ignored)}</p>" if ignored else ""
    left = f"{picture}{_outcome_html(rec)}{_timings_html(rec)}"
    right = (f"<h3>objects perceived ({len(rec.get('objects') or [])})</h3>{_objects_html(rec)}{extra}"
             f"<h3>symbolic state</h3>{_state_html(rec)}{_decision_html(rec)}{_truth_html(rec)}")
    return (f"<section class='iteration' id='iter-{it:02d}' data-iteration='{it}'>"
            f"<h2>Iteration {it:02d}: <span class='{_status_class(status)}'>{_e(status)}</span></h2>{err}"
            f"<div class='grid'><div>{left}</div><div>{right}</div></div></section>")


def report_html(run_dir: str | Path) -> str:
    """The text of ``report.html`` for the run folder ``run_dir`` (see the module docstring)."""
    run_dir = Path(run_dir)
    trace = _read_json(run_dir / "trace.json") or {}
    meta = trace.get("meta") or {}
    iterations = trace.get("iterations") or []
    summary = _read_json(run_dir / "summary.json") or meta.get("summary") or {}
    title = f"tcf episode: {meta.get('scene', run_dir.name)}, seed {meta.get('seed', '?')}"
    parts = [f"<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'><title>{_e(title)}</title>"
             f"<style>{STYLE}</style></head><body><h1>{_e(title)}</h1>"]
    if not summary:
        parts.append("<p class='err'>no summary.json: the episode is still running or ended before writing it; "
                     "the iterations below are the ones the trace has</p>")
    parts.append(_summary_html(summary, meta, run_dir))
    gif = data_uri(run_dir / "episode.gif", "image/gif")
    if gif:
        parts.append(f"<h2>The episode from the overview camera</h2><img class='pic' id='animation' alt='episode animation' src='{gif}'>")
    if iterations:
        parts.append("<nav>" + "".join(f"<a href='#iter-{int(r.get('iteration', 0)):02d}'>{int(r.get('iteration', 0)):02d} "
                                        f"{_e(r.get('action') or r.get('status', ''))}</a>" for r in iterations) + "</nav>")
    parts += [iteration_html(r, run_dir) for r in iterations]
    if not iterations:
        parts.append("<p>no iteration was recorded</p>")
    parts.append("</body></html>\n")
    return "".join(parts)


def write_report(run_dir: str | Path) -> Path | None:
    """Write ``<run_dir>/report.html`` (atomically); None, with a warning, when it cannot be written.

    Never raises: it runs in the loop's ``finally``, where an episode's own error must win.
    """
    run_dir = Path(run_dir)
    path = run_dir / REPORT_FILE
    try:
        text = report_html(run_dir)
        tmp = path.with_name(f".{path.name}.tmp")
        tmp.write_text(text, encoding="utf-8")
        tmp.replace(path)
        return path
    except Exception as exc:  # noqa: BLE001
        log.warning("could not write %s: %s: %s", path, type(exc).__name__, exc)
        return None
