#!/usr/bin/python3
"""report.html for a spacs campaign folder: the pass rate with its 95 % Wilson
interval, the distribution of every enveloped metric (histogram of the runs,
passed and not passed stacked, envelope limits drawn) and the worst runs with
their seeds and the command that re-flies each alone.

usage: /usr/bin/python3 tools/report/make_campaign_report.py CAMPAIGN_DIR

Reads summary.json and runs/NNNN/{result,metrics}.json; writes report.html
with the figures embedded (self-contained) and each as report_*.png beside it.
Runs on Debian's python3 with numpy and matplotlib (nothing from PyPI).
"""

import html
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")  # headless: no display on CI machines
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from make_report import figure_to_png  # noqa: E402  (the run report's: same size and embedding)

# Shown even without an envelope on them: what a reader of a campaign asks first.
HEADLINE = ["max_alpha_deg", "max_abs_beta_deg", "max_attitude_error_deg", "max_abs_elevator_deg",
            "saturation_fraction", "settling_time_s"]


def load_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def envelope_value(metrics, name):
    """The value a bound judged (max_abs_deflection_deg is not a top-level key)."""
    bound = metrics.get("bounds", {}).get(name)
    if bound is not None:
        return bound.get("value")
    return metrics.get(name)


def histogram(name, passed, failed, envelope, path):
    fig, ax = plt.subplots(figsize=(5.2, 3.2))
    data = [np.asarray(passed, float), np.asarray(failed, float)]
    both = np.concatenate(data)
    bins = np.histogram_bin_edges(both, bins=min(30, max(5, int(np.sqrt(both.size)) + 1)))
    ax.hist(data, bins=bins, stacked=True, color=["tab:green", "tab:red"],
            label=[f"passed ({len(passed)})", f"not passed ({len(failed)})"])
    for key, style in (("min", "--"), ("max", "--")):
        if envelope and key in envelope:
            ax.axvline(envelope[key], color="k", linestyle=style, linewidth=1.2, label=f"envelope {key}")
    ax.set_xlabel(name)
    ax.set_ylabel("runs")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    return figure_to_png(fig, path)


def main(argv):
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    folder = argv[1]
    summary = load_json(os.path.join(folder, "summary.json"))
    if summary is None:
        print(f"{folder}: no summary.json (run spacs campaign --gather {folder})", file=sys.stderr)
        return 2
    runs = []
    for index in range(summary.get("requested_runs", 0)):
        run = os.path.join(folder, "runs", f"{index:04d}")
        result = load_json(os.path.join(run, "result.json"))
        if result is None:
            continue
        runs.append((result, load_json(os.path.join(run, "metrics.json")) or {}))
    envelopes = summary.get("envelopes") or {}
    names = list(envelopes) + [n for n in HEADLINE if n not in envelopes]
    figures = []
    for name in names:
        passed, failed = [], []
        for result, metrics in runs:
            v = envelope_value(metrics, name)
            if isinstance(v, (int, float)):
                (passed if result.get("passed") else failed).append(v)
        if not passed and not failed:
            continue
        png = histogram(name, passed, failed, envelopes.get(name), os.path.join(folder, f"report_{name}.png"))
        figures.append((name, png))

    lo, hi = summary.get("pass_rate_ci95", [0, 1])
    rate = summary.get("pass_rate")
    rate_text = "n/a" if rate is None else f"{100 * rate:.1f} %"
    out = ["<!doctype html><html><head><meta charset='utf-8'>",
           f"<title>spacs campaign {html.escape(str(summary.get('campaign')))}</title>",
           "<style>body{font-family:sans-serif;margin:2em;max-width:72em}table{border-collapse:collapse}"
           "td,th{border:1px solid #ccc;padding:3px 8px;text-align:right}th{background:#eee}"
           "td.l{text-align:left}code{font-size:90%}.fig{display:inline-block;margin:4px}</style></head><body>",
           f"<h1>Campaign {html.escape(str(summary.get('campaign')))}</h1>",
           f"<p>Base scenario <b>{html.escape(str(summary.get('base')))}</b>, master seed "
           f"{summary.get('master_seed')}, {summary.get('runs')} of {summary.get('requested_runs')} runs with a "
           f"result ({summary.get('missing_runs')} missing).</p>",
           f"<p style='font-size:130%'>Pass rate <b>{rate_text}</b> ({summary.get('passed')} of "
           f"{summary.get('runs')}), 95 % Wilson interval [{100 * lo:.1f} %, {100 * hi:.1f} %]</p>",
           f"<p>Outcomes: {html.escape(json.dumps(summary.get('outcomes', {})))}. Envelopes: "
           f"<code>{html.escape(json.dumps(envelopes))}</code></p>",
           "<h2>Metric distributions</h2>"]
    for name, png in figures:
        out.append(f"<div class='fig'><img alt='{html.escape(name)}' src='data:image/png;base64,{png}'></div>")
    out.append("<h2>Statistics</h2><table><tr><th>metric</th><th>count</th><th>mean</th><th>std</th>"
               "<th>min</th><th>p05</th><th>p50</th><th>p95</th><th>max</th></tr>")
    for name, st in sorted(summary.get("metrics", {}).items()):
        cells = "".join(f"<td>{st[k]:.4g}</td>" for k in ("mean", "std", "min", "p05", "p50", "p95", "max"))
        out.append(f"<tr><td class='l'>{html.escape(name)}</td><td>{st['count']}</td>{cells}</tr>")
    out.append("</table><h2>Worst runs</h2><table><tr><th>run</th><th>seed</th><th>outcome</th><th>passed</th>"
               "<th>margin</th><th>missed bounds</th><th>re-run alone</th></tr>")
    for w in summary.get("worst_runs", []):
        margin = "-" if w.get("margin") is None else f"{w['margin']:.3f}"
        out.append(f"<tr><td>{w['index']:04d}</td><td>{w['seed']}</td><td class='l'>{html.escape(w['outcome'])}"
                   f"{(' : ' + html.escape(w['error'])) if w.get('error') else ''}</td>"
                   f"<td>{'yes' if w['passed'] else 'no'}</td><td>{margin}</td>"
                   f"<td class='l'>{html.escape(', '.join(w['missed_bounds']))}</td>"
                   f"<td class='l'><code>{html.escape(w['rerun'])}</code></td></tr>")
    out.append("</table><p>Margin: the smallest distance to a bound relative to the bound's limit "
               "(negative: missed).</p></body></html>")
    with open(os.path.join(folder, "report.html"), "w") as f:
        f.write("\n".join(out))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
