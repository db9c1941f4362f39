"""Plots a model-diagnosis report (JSON written by the C++ diagnosis tool) as PNG files:

  fit_force.png      per setting, z-scores of the force observables for baseline and best candidate
                     (two markers per observable, dashed lines at +-2, significant rows shaded red);
  fit_roughness.png  per setting, dRa along x_w (interval midpoints, mm): real with error bars,
                     baseline with a +-se band, best fit; significant intervals shaded red;
  ranking.png        delta_BIC per candidate (best at top), dashed line at 10 ("evidence"),
                     each candidate's fitted values (name=value±error, ±spread(DEM) for the chosen one) next to its bar;
                     a candidate past the line that was not named hatched and marked so, a flow candidate
                     screened on its interpolation (no DEM runs at its value) marked "interpolated".

usage: /usr/bin/python3 scripts/plot_diagnosis.py REPORT.json [--out DIR]   (DIR: the JSON's folder)
Each written path is printed; a plot without data is skipped with the reason on stderr.
"""
import argparse
import json
import math
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.transforms  # noqa: E402
import numpy as np  # noqa: E402

MAX_COLUMNS = 4


def num(value):
    """float(value), or NaN for null / missing / non-numeric entries."""
    try:
        return float(value)
    except (TypeError, ValueError):
        return math.nan


def by_setting(observables):
    """{setting: [observable, ...]} in order of first appearance."""
    groups = {}
    for o in observables:
        groups.setdefault(o.get("setting", "?"), []).append(o)
    return groups


def subplot_grid(count, width, height, **kwargs):
    columns = min(count, MAX_COLUMNS)
    rows = math.ceil(count / columns)
    fig, axes = plt.subplots(rows, columns, figsize=(width * columns, height * rows), squeeze=False,
                             layout="constrained", **kwargs)
    for ax in axes.flat[count:]:
        ax.set_visible(False)
    return fig, axes.flat


def plot_force(groups, best, path):
    names = list(dict.fromkeys(o.get("name", "?") for obs in groups.values() for o in obs))
    row = {name: i for i, name in enumerate(names)}  # one shared row per observable name
    fig, axes = subplot_grid(len(groups), 4.0, 1.0 + 0.4 * len(names), sharey=True)
    for ax, (setting, obs) in zip(axes, groups.items()):
        y = [row[o.get("name", "?")] for o in obs]
        for i, o in zip(y, obs):
            if o.get("significant"):
                ax.axhspan(i - 0.4, i + 0.4, color="tab:red", alpha=0.2, lw=0)
        ax.plot([num(o.get("z_baseline")) for o in obs], y, "o", mfc="none", color="tab:gray", label="baseline")
        ax.plot([num(o.get("z_best")) for o in obs], y, "D", color="tab:blue", label=f"best ({best})")
        for limit in (-2, 2):
            ax.axvline(limit, color="k", ls="--", lw=0.8)
        ax.axvline(0, color="k", lw=0.5)
        ax.set_xlabel("z-score")
        ax.set_title(setting, fontsize=10)
        ax.grid(axis="x", alpha=0.3)
    axes[0].set_yticks(range(len(names)), names)
    axes[0].set_ylim(len(names) - 0.5, -0.5)  # first observable at the top
    axes[0].legend(fontsize=8, loc="best")
    fig.suptitle(f"force observables: baseline vs best ({best})")
    save(fig, path)


def plot_roughness(groups, best, path):
    fig, axes = subplot_grid(len(groups), 4.5, 3.5)
    for ax, (setting, obs) in zip(axes, groups.items()):
        obs = sorted(obs, key=lambda o: num(o.get("x_lo_m")) + num(o.get("x_hi_m")))
        lo = np.array([num(o.get("x_lo_m")) for o in obs]) * 1e3
        hi = np.array([num(o.get("x_hi_m")) for o in obs]) * 1e3
        x = 0.5 * (lo + hi)
        column = {k: np.array([num(o.get(k)) for o in obs]) for k in ("real", "real_se", "baseline", "baseline_se", "best")}
        for a, b, o in zip(lo, hi, obs):
            if o.get("significant"):
                ax.axvspan(a, b, color="tab:red", alpha=0.12, lw=0)
        ax.fill_between(x, column["baseline"] - column["baseline_se"], column["baseline"] + column["baseline_se"],
                        color="tab:gray", alpha=0.3, lw=0)
        ax.plot(x, column["baseline"], "-", color="tab:gray", label="baseline")
        ax.plot(x, column["best"], "-", color="tab:blue", label=f"best ({best})")
        ax.errorbar(x, column["real"], yerr=column["real_se"], fmt="o", color="k", ms=4, capsize=2, label="real")
        ax.set_xlabel("x_w (mm)")
        ax.set_ylabel("dRa (%)")
        ax.set_title(setting, fontsize=10)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8, loc="best")
    fig.suptitle("roughness: dRa along x_w (red: significant deviation)")
    save(fig, path)


def describe(values):
    """name=value±error, ±spread(DEM) where the spread over the DEM runs was estimated, and
    where the fit ended at an end of the range searched (a limit, not an estimate), which end."""
    def one(v):
        text = f"{v.get('name', '?')}={num(v.get('value')):.3g}"
        if num(v.get("error")) > 0:  # the ordinary parameters have no curvature error
            text += f"±{num(v.get('error')):.2g}"
        if v.get("dem_error") is not None:
            text += f"±{num(v.get('dem_error')):.2g}(DEM)"
        if v.get("at_end"):
            text += f" (at the {v['at_end']} end)"
        return text
    return ", ".join(one(v) for v in values)


def plot_ranking(ranking, best, turned_down, path):
    # Best (largest delta BIC) first, at the top: the axis is inverted below.
    ranking = sorted(ranking, key=lambda r: -num(r.get("delta_bic")) if math.isfinite(num(r.get("delta_bic"))) else math.inf)
    delta = np.array([num(r.get("delta_bic")) for r in ranking])
    y = np.arange(len(ranking))
    # The fitted values stand to the right of the axes, which keep their width however long the
    # values are (the saved figure grows to hold them).
    fig, ax = plt.subplots(figsize=(5, 1.0 + 0.5 * len(ranking)))
    colours = ["tab:blue" if r.get("label") == best else "tab:gray" for r in ranking]
    # A candidate past the evidence line that was not named is hatched: the findings say why.
    bars = ax.barh(y, np.nan_to_num(delta), color=colours, edgecolor="white")
    for bar, r in zip(bars, ranking):
        if r.get("label") in turned_down:
            bar.set_hatch("//")
    ax.axvline(10, color="k", ls="--", lw=0.8)
    ax.text(10, 0.01, " evidence", transform=ax.get_xaxis_transform(), va="bottom", fontsize=8)
    beside = matplotlib.transforms.blended_transform_factory(ax.transAxes, ax.transData)
    for row, r in zip(y, ranking):
        # A flow candidate screened and not run at its value stands at its interpolated score.
        notes = (["not named"] if r.get("label") in turned_down else []) + \
                (["interpolated"] if r.get("screened") and "interpolated_chi2" not in r else [])
        note = f" ({', '.join(notes)})" if notes else ""
        ax.text(1.02, row, f"[{r.get('parameters', '?')} par.]{note} {describe(r.get('values') or [])}", transform=beside,
                va="center", fontsize=7)
    ax.set_yticks(y, [r.get("label", "?") for r in ranking])
    ax.invert_yaxis()
    ax.set_xlim(left=0, right=max(12.0, 1.1 * np.nanmax(delta, initial=0)))
    ax.set_xlabel("ΔBIC")
    ax.set_title(f"model ranking (best: {best})")
    save(fig, path)


def save(fig, path):
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)
    print(path)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("report", type=pathlib.Path)
    parser.add_argument("--out", type=pathlib.Path, help="output folder (default: the report's folder)")
    args = parser.parse_args()
    try:
        report = json.loads(args.report.read_text())
    except (OSError, ValueError) as e:
        sys.exit(f"{args.report}: {e}")
    out = args.out or args.report.resolve().parent
    out.mkdir(parents=True, exist_ok=True)
    best = report.get("best") or "?"
    observables = report.get("observables") or []

    part = {p: by_setting([o for o in observables if o.get("part") == p]) for p in ("force", "roughness")}
    plots = [("fit_force.png", plot_force, part["force"], "no force observables"),
             ("fit_roughness.png", plot_roughness, part["roughness"], "no roughness observables"),
             ("ranking.png", lambda data, best, path: plot_ranking(data, best, set(report.get("turned_down") or []), path),
              report.get("ranking") or [], "empty ranking")]
    for filename, plot, data, reason in plots:
        if data:
            plot(data, best, out / filename)
        else:
            print(f"skipping {filename}: {reason}", file=sys.stderr)


if __name__ == "__main__":
    main()
