"""Reports a user reads in a browser: an episode's ``report.html`` and its ``episode.gif``
(:mod:`tcf.report.episode`, :mod:`tcf.report.animation`), a sweep's ``results.html``
(:mod:`tcf.report.sweep`)."""

from tcf.report.episode import REPORT_FILE, report_html, write_report

__all__ = ["REPORT_FILE", "report_html", "write_report"]
