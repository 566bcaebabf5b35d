"""Benchmarks run by ``tcf-bench bench=NAME``: each prints a table and a last-line JSON object."""
