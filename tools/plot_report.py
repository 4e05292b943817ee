#!/usr/bin/python3
"""Plot a metric of a pdeode batch against a swept key.

    tools/plot_report.py DIR/summary.csv --x KEY.PATH --y METRIC [-o FIGURE.{png,pdf,svg}]

Reads the summary written by `pdeode batch` (docs/batch.md) and draws METRIC against the swept
key KEY.PATH, one line per combination of the other swept keys. Only complete runs are drawn;
the title says how many are left out. Numeric values are placed on a numeric axis, anything else
(lists of poles, names) in the order of the file. Usually started by `pdeode report`.
Uses Debian's python3-matplotlib (installed by tools/setup.sh); figure conventions docs/figures.md.
"""
import argparse
import csv
import os
import sys

MISSING_MODULES = 3  # a distinct exit status for "matplotlib is not installed"

try:
    import matplotlib.pyplot as plt

    import pdeode_figures as figures
except ImportError as error:
    print(f"plot_report.py: {error}; install python3-matplotlib", file=sys.stderr)
    sys.exit(MISSING_MODULES)


def as_number(text):
    try:
        return float(text)
    except ValueError:
        return None


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("summary", help="summary.csv written by `pdeode batch`")
    parser.add_argument("--x", required=True, help="a swept key path (a column before 'status')")
    parser.add_argument("--y", required=True, help="a metric (a column after 'message')")
    parser.add_argument("-o", "--output", help="figure to write, .png, .pdf or .svg (default: a PNG beside the summary)")
    args = parser.parse_args()
    try:
        with open(args.summary, newline="", encoding="utf-8") as stream:
            rows = list(csv.reader(stream))
    except OSError as error:
        sys.exit(f"plot_report.py: error: {args.summary}: {error}")
    if not rows or rows[0][0] != "run_id" or "status" not in rows[0]:
        sys.exit(f"plot_report.py: error: {args.summary}:1: not a pdeode batch summary")
    header, rows = rows[0], rows[1:]
    status_column = header.index("status")
    keys = header[1:status_column]
    if args.x not in keys:
        sys.exit(f"plot_report.py: error: --x {args.x}: not a swept key; expected one of {', '.join(keys)}")
    if args.y not in header[status_column + 2:]:
        sys.exit(f"plot_report.py: error: --y {args.y}: not a metric column of {args.summary}")
    x_column, y_column = header.index(args.x), header.index(args.y)
    others = [header.index(key) for key in keys if key != args.x]

    complete = [row for row in rows if row[status_column] == "complete" and row[y_column] != ""]
    numeric = all(as_number(row[x_column]) is not None for row in complete)
    categories = []
    for row in rows:
        if row[x_column] not in categories:
            categories.append(row[x_column])
    groups = {}
    for row in complete:
        label = ", ".join(f"{header[c]}={row[c]}" for c in others)
        x = as_number(row[x_column]) if numeric else categories.index(row[x_column])
        groups.setdefault(label, []).append((x, float(row[y_column])))

    output = args.output or os.path.join(os.path.dirname(args.summary), f"{args.y}_vs_{args.x}.png")
    figures.output_format("plot_report.py", output)
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    for index, (label, points) in enumerate(groups.items()):
        points.sort()
        style = figures.design_style(index)
        ax.plot([p[0] for p in points], [p[1] for p in points], color=style["color"], linestyle=style["linestyle"],
                marker=style["marker"] or "o", label=label or None)
    if not numeric:
        ax.set_xticks(range(len(categories)))
        ax.set_xticklabels(categories, rotation=30, ha="right")
    left_out = len(rows) - len(complete)
    note = f" ({left_out} run{'s' if left_out != 1 else ''} not complete, not shown)" if left_out else ""
    ax.set_title(f"{figures.metric_label(args.y)} against {figures.key_label(args.x)}{note}")
    ax.set_xlabel(figures.key_label(args.x))
    ax.set_ylabel(figures.metric_label(args.y))
    if any(groups) and len(groups) > 1:
        ax.legend(fontsize="small")
    figures.save(fig, output, "plot_report.py")
    print(f"plot_report.py: wrote {output}")


if __name__ == "__main__":
    main()
