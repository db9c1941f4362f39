"""Plots the x_w profile of a roughness prediction: contact intensity I_c and predicted dRa along
x_w across the measured face (SPEC 8 and 9).

usage: /usr/bin/python3 scripts/plot_profile.py PROFILE.csv [-o OUT.png] [--title TITLE]

PROFILE.csv is written by vf::predict::write_profile_csv (columns x_w_m, intensity_W_m2,
dRa_percent, Ra_um, contacts, fit_range, ...). OUT.png defaults to PROFILE.png next to the CSV.
Points whose I_c lies outside the range the power law was fitted on (fit_range below/above) are
drawn hollow and labelled "extrapolated"; columns without contact work (fit_range none) as crosses.
"""
import argparse
import csv
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt  # noqa: E402

NUMERIC = ("x_w_m", "intensity_W_m2", "dRa_percent", "Ra_um")


def read_profile(path):
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        missing = [c for c in NUMERIC + ("fit_range",) if c not in (reader.fieldnames or [])]
        if missing:
            sys.exit(f"{path}: missing column(s) {', '.join(missing)}")
        rows = []
        for line, r in enumerate(reader, start=2):
            try:
                rows.append({**{k: float(r[k]) for k in NUMERIC}, "fit_range": r["fit_range"].strip()})
            except (TypeError, ValueError):
                sys.exit(f"{path}:{line}: bad number in {r}")
    if not rows:
        sys.exit(f"{path}: no profile points")
    return rows


def scatter(ax, rows, key, colour, label):
    """Markers by fit range: filled inside, hollow extrapolated, x without contact work."""
    groups = {
        "inside": dict(marker="o", facecolors=colour, edgecolors=colour, label=f"{label}"),
        "below": dict(marker="o", facecolors="none", edgecolors=colour, label=f"{label}, extrapolated"),
        "above": dict(marker="o", facecolors="none", edgecolors=colour, label=None),
        "none": dict(marker="x", c=colour, label=f"{label}, no contact work"),
    }
    for name, style in groups.items():
        pts = [r for r in rows if r["fit_range"] == name]
        if name == "above" and not any(r["fit_range"] == "below" for r in rows):
            style["label"] = f"{label}, extrapolated"
        if pts:
            ax.scatter([1e3 * r["x_w_m"] for r in pts], [r[key] for r in pts], zorder=3, **style)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("csv", type=pathlib.Path)
    parser.add_argument("-o", "--output", type=pathlib.Path)
    parser.add_argument("--title", default=None)
    args = parser.parse_args()
    rows = read_profile(args.csv)
    out = args.output or args.csv.with_suffix(".png")

    x = [1e3 * r["x_w_m"] for r in rows]
    fig, ax = plt.subplots(figsize=(8, 5.2))
    ax.plot(x, [r["intensity_W_m2"] for r in rows], color="tab:blue", lw=1)
    scatter(ax, rows, "intensity_W_m2", "tab:blue", "I_c")
    ax.set_xlabel("x_w [mm]")
    ax.set_ylabel("contact intensity I_c [W/m$^2$]", color="tab:blue")
    ax.tick_params(axis="y", colors="tab:blue")
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)

    ax2 = ax.twinx()
    ax2.plot(x, [r["dRa_percent"] for r in rows], color="tab:red", lw=1)
    scatter(ax2, rows, "dRa_percent", "tab:red", "dRa")
    ax2.set_ylabel("predicted dRa [%]", color="tab:red")
    ax2.tick_params(axis="y", colors="tab:red")
    ax2.set_ylim(0, 100)

    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = ax2.get_legend_handles_labels()
    ax.legend(h1 + h2, l1 + l2, loc="upper center", bbox_to_anchor=(0.5, -0.14), fontsize=8, ncol=3, frameon=False)
    ax.set_title(args.title or f"Profile across the measured face: {args.csv.name}")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
