"""``results.html``: a sweep's page, each job's ``report.html`` linked beside the aggregate.

:func:`write_sweep_results` writes it into the sweep folder: the aggregate (the Markdown of
``results.md`` for ``tcf-bench -m bench=clearing`` sweeps, rendered as HTML tables), the plots
(embedded PNGs) and one row per job: its folder (a link to its ``report.html``, relative, so
the sweep folder can be moved or copied), its overrides, how the episode ended, the objects
in the bin, the actions, backtracks and wall-clock seconds, read from the job's
``summary.json``. A plain ``tcf -m`` sweep gets the same page from :class:`tcf.app.SweepReport`
(:func:`sweep_line` is its one aggregate line).
"""

from __future__ import annotations

import html
import json
import os
from pathlib import Path
from typing import Any, Sequence
from urllib.parse import quote

from tcf.report.episode import REPORT_FILE, STYLE, data_uri

RESULTS_FILE = "results.html"


def _e(value: Any) -> str:
    return html.escape(str(value), quote=True)


def markdown_html(text: str) -> str:
    """The subset of Markdown ``results.md`` uses (``#`` headings, ``|`` tables, paragraphs) as HTML."""
    out: list[str] = []
    table: list[list[str]] = []

    def flush() -> None:
        if not table:
            return
        head, *rows = table
        out.append("<table><tr>" + "".join(f"<th>{_e(c)}</th>" for c in head) + "</tr>"
                   + "".join("<tr>" + "".join(f"<td>{_e(c)}</td>" for c in r) + "</tr>" for r in rows) + "</table>")
        table.clear()

    for line in text.splitlines():
        s = line.strip()
        if s.startswith("|") and set(s) <= set("|-: "):  # the header's separator row
            continue
        if s.startswith("|"):
            table.append([c.strip().replace("\\|", "|") for c in s.strip("|").split(" | ")])
            continue
        flush()
        if s.startswith("#"):
            level = min(len(s) - len(s.lstrip("#")) + 1, 4)
            out.append(f"<h{level}>{_e(s.lstrip('#').strip())}</h{level}>")
        elif s:
            out.append(f"<p>{_e(s)}</p>")
    flush()
    return "\n".join(out)


def _overrides(job_dir: Path) -> str:
    try:
        import yaml

        return " ".join(str(o) for o in (yaml.safe_load((job_dir / ".hydra" / "overrides.yaml").read_text()) or []))
    except (OSError, ValueError, ImportError):
        return ""
    except Exception:  # noqa: BLE001 - a YAML error: no overrides shown
        return ""


def job_row(job_dir: Path, sweep_dir: Path) -> dict[str, Any]:
    """One job of the page: ``folder`` (relative to the sweep), ``report`` (relative link or None),
    ``overrides``, ``summary`` (the job's ``summary.json``, {} when there is none) and ``error``."""
    job_dir = Path(job_dir)
    try:
        rel = os.path.relpath(job_dir, sweep_dir)
    except ValueError:
        rel = str(job_dir)
    try:
        summary = json.loads((job_dir / "summary.json").read_text(encoding="utf-8"))
    except (OSError, ValueError):
        summary = {}
    error = ""
    err = job_dir / "error.txt"
    if err.is_file():
        try:
            error = err.read_text(encoding="utf-8").splitlines()[0]
        except (OSError, IndexError):
            error = ""
    report = job_dir / REPORT_FILE
    href = quote(f"{Path(rel).as_posix()}/{REPORT_FILE}")  # override folder names hold = , / and maybe # or %
    return {"folder": rel, "report": href if report.is_file() else None,
            "overrides": _overrides(job_dir), "summary": summary, "error": error}


def results_html(sweep_dir: Path, job_dirs: Sequence[Path], aggregate_md: str = "", plots: Sequence[str | Path] = (),
                 title: str = "") -> str:
    """The text of ``results.html`` (see the module docstring); ``plots`` are PNG files, embedded."""
    sweep_dir = Path(sweep_dir)
    jobs = [job_row(Path(d), sweep_dir) for d in job_dirs]
    cleared = sum(bool(j["summary"].get("cleared")) for j in jobs)
    failed = sum(bool(j["error"]) or str(j["summary"].get("stop_reason", "")).startswith("error") for j in jobs)
    title = title or f"tcf sweep: {sweep_dir.name}"
    parts = [f"<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'><title>{_e(title)}</title>"
             f"<style>{STYLE}</style></head><body><h1>{_e(title)}</h1>",
             f"<p>{len(jobs)} jobs: {cleared} cleared the table, {failed} failed. Folder "
             f"<span class='mono'>{_e(sweep_dir.resolve())}</span>.</p>"]
    if aggregate_md:
        parts.append(f"<div id='aggregate'>{markdown_html(aggregate_md)}</div>")
    shown = [(Path(p), data_uri(Path(p), "image/png")) for p in plots]
    if any(uri for _, uri in shown):
        parts.append("<h2>Plots</h2><div class='grid'>" + "".join(
            f"<div><img class='pic plot' alt='{_e(p.stem)}' src='{uri}'></div>" for p, uri in shown if uri) + "</div>")
    parts.append("<h2>Jobs</h2><table id='jobs'><tr><th>job</th><th>overrides</th><th>result</th><th>in the bin</th>"
                 "<th>actions</th><th>backtracks</th><th>seconds</th></tr>")
    for j in jobs:
        s = j["summary"]
        link = (f"<a class='report' href='{_e(j['report'])}'>{_e(j['folder'])}</a>" if j["report"] else _e(j["folder"]))
        if j["error"]:
            result = f"<span class='bad'>{_e(j['error'])}</span>"
        elif s:
            cls = "ok" if s.get("cleared") else "warn"
            result = f"<span class='{cls}'>{_e(s.get('stop_reason', '?'))}</span>"
        else:
            result = "<span class='bad'>no summary.json</span>"
        actions = s.get("actions") or {}
        secs = (s.get("times") or {}).get("total")
        parts.append(
            f"<tr><td>{link}</td><td class='mono'>{_e(j['overrides'])}</td><td>{result}</td>"
            f"<td>{_e(s.get('objects_removed', '-'))}/{_e(s.get('objects_initial', '-'))}</td>"
            f"<td>{_e(sum(int(v) for v in actions.values()) if actions else '-')}</td>"
            f"<td>{_e(s.get('backtracks', '-'))}</td><td>{_e(f'{float(secs):.1f}' if secs is not None else '-')}</td></tr>")
    parts.append("</table></body></html>\n")
    return "".join(parts)


def write_sweep_results(sweep_dir: str | Path, job_dirs: Sequence[str | Path], aggregate_md: str = "",
                        plots: Sequence[str | Path] = (), title: str = "") -> Path:
    """Write ``<sweep_dir>/results.html`` (atomically) and return its path."""
    sweep_dir = Path(sweep_dir)
    path = sweep_dir / RESULTS_FILE
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(results_html(sweep_dir, [Path(d) for d in job_dirs], aggregate_md, plots, title), encoding="utf-8")
    tmp.replace(path)
    return path


def sweep_line(command: str, sweep_dir: Path, job_dirs: Sequence[Path], results: Path | None) -> dict[str, Any]:
    """The one aggregate result line of a plain sweep: jobs, cleared, failed, objects in the bin of all, actions, the page."""
    jobs = [job_row(Path(d), Path(sweep_dir)) for d in job_dirs]
    summaries = [j["summary"] for j in jobs]
    return {
        "command": command, "sweep": True, "jobs": len(jobs),
        "cleared": sum(bool(s.get("cleared")) for s in summaries),
        "failed": sum(bool(j["error"]) or str(j["summary"].get("stop_reason", "")).startswith("error") for j in jobs),
        "objects_removed": sum(int(s.get("objects_removed") or 0) for s in summaries),
        "objects_initial": sum(int(s.get("objects_initial") or 0) for s in summaries),
        "actions": sum(sum(int(v) for v in (s.get("actions") or {}).values()) for s in summaries),
        "results_html": str(results) if results else None, "run_dir": str(Path(sweep_dir).resolve()),
    }
