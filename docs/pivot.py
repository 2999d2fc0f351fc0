#!/usr/bin/env python3
"""Pivots a sweep's runs.csv into a Markdown table (standard library only).

Usage: pivot.py RUNS.csv ROW_KEY COLUMN_KEY METRIC [METRIC...] [--fmt=.3g] [--where=KEY=VALUE]

Rows are the values of ROW_KEY, columns those of COLUMN_KEY (e.g. `controller`), each
cell the metric(s) of the one run at that pair ("failed" for a failed run, "surfaced" for
one whose hull broke the sea surface). Used by
docs/studies.sh for the README's study tables.
"""
import csv
import sys


def fmt(cell, spec):
    if cell == "":
        return "–"
    try:
        return format(float(cell), spec)
    except ValueError:
        return cell


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    spec = next((a.split("=", 1)[1] for a in sys.argv[1:] if a.startswith("--fmt=")), ".3g")
    wheres = [a.split("=", 1)[1].split("=", 1) for a in sys.argv[1:] if a.startswith("--where=")]
    path, row_key, col_key, *metrics = args
    rows = [r for r in csv.DictReader(open(path)) if all(r[k] == v for k, v in wheres)]
    row_values = list(dict.fromkeys(r[row_key] for r in rows))
    col_values = list(dict.fromkeys(r[col_key] for r in rows))
    cell = {}
    for r in rows:
        if r["status"] != "ok":
            # A run whose hull broke the sea surface (SPEC §14) says so in its error.
            surfaced = r["status"] == "surfaced" or r.get("error", "").startswith("surfaced")
            text = "surfaced" if surfaced else "failed"
        else:
            text = " / ".join(fmt(r[m], spec) for m in metrics)
        cell[(r[row_key], r[col_key])] = text
    print(f"| {row_key} \\ {col_key} | " + " | ".join(col_values) + " |")
    print("|---|" + "---:|" * len(col_values))
    for rv in row_values:
        print(f"| {rv} | " + " | ".join(cell.get((rv, cv), "") for cv in col_values) + " |")
    print()
    print(f"Cells: {' / '.join(metrics)}.")


if __name__ == "__main__":
    main()
