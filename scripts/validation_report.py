"""Validation report of the machine model (issue 3): runs the force sensor in 30 kg of each
media type at 120, 140 and 160 min^-1 and writes report.md with PNG plots of the flow field,
the sensor's path and the contact forces against disc speed.

usage: /usr/bin/python3 scripts/validation_report.py [--out DIR] [--media NAME ...]
                                                   [--speeds 120 140 160] [--mass KG] [--duration S]
                                                   [--spin-up S] [--stiffness-factor F] [--report-only]

Long: the first run of each media type pours and settles its fill (saved under results/fills and
reused); each run then simulates spin-up and the measurement window. Every run is an ordinary
machine config written into the output folder, so any of them can be rerun with vf_run.
"""
import argparse
import csv
import math
import pathlib
import subprocess
import sys

from machine_config import write_machine_config

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
RUNNER = ROOT / "build/devel/lib/virtual_finishing/vf_run"


def slug(text):
    return "".join(c if c.isalnum() else "_" for c in text)


def write_config(folder, media, speed, args):
    changes = {"media": media, "disc_speed_rpm": speed}
    if args.mass is not None:
        changes["media_mass"] = args.mass
    if args.duration is not None:
        changes["duration"] = args.duration
    if args.spin_up is not None:
        changes["spin_up_time"] = args.spin_up
    dem = {} if args.stiffness_factor is None else {"stiffness_factor": args.stiffness_factor}
    return write_machine_config(folder / "config.yaml", dem_overrides=dem, **changes)


def read_summary(folder):
    """The named figures of summary.txt (name value lines)."""
    figures = {}
    for line in (folder / "summary.txt").read_text().splitlines():
        parts = line.rsplit(None, 1)
        if len(parts) == 2:
            try:
                figures[parts[0].strip()] = float(parts[1])
            except ValueError:
                pass
    return figures


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def region_force(folder, region=None):
    """Mean peak normal force (N) and contact count on one region of the sensor, or on all of it."""
    rows = [r for r in read_csv(folder / "region_contacts.csv") if region is None or r["region"] == region]
    n = sum(int(r["contacts"]) for r in rows)
    if n == 0:
        return 0.0, 0
    return sum(float(r["mean_peak_normal_force_N"]) * int(r["contacts"]) for r in rows) / n, n


def plot_flow(runs, out):
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.5))
    for (media, speed), folder in runs.items():
        prof = read_csv(folder / "flow_profile.csv")
        r = [1e3 * float(p["radius_m"]) for p in prof]
        label = f"{media}, {speed} min^-1"
        ax[0].plot(r, [float(p["mean_tangential_speed_m_s"]) for p in prof], label=label)
        ax[1].plot(r, [float(p["mean_vertical_speed_m_s"]) for p in prof], label=label)
        ax[2].plot(r, [1e3 * float(p["bed_top_m"]) for p in prof], label=label)
    ax[0].set(xlabel="radius [mm]", ylabel="mean tangential speed [m/s]", title="Circulation round the bowl")
    ax[1].set(xlabel="radius [mm]", ylabel="mean vertical speed [m/s]", title="Up at the wall, down at the centre")
    ax[2].set(xlabel="radius [mm]", ylabel="bed top [mm]", title="Bed height")
    ax[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out, dpi=90)
    plt.close(fig)


def plot_paths(runs, out):
    fig, ax = plt.subplots(1, 2, figsize=(11, 5))
    for (media, speed), folder in runs.items():
        rows = read_csv(folder / "workpiece_path.csv")
        x = [1e3 * float(p["x_m"]) for p in rows]
        y = [1e3 * float(p["y_m"]) for p in rows]
        z = [1e3 * float(p["z_m"]) for p in rows]
        ax[0].plot(x, y, lw=0.8, label=f"{media}, {speed}")
        ax[1].plot([math.hypot(a, b) for a, b in zip(x, y)], z, lw=0.8)
    ax[0].add_patch(plt.Circle((0, 0), 200, fill=False, color="k"))
    ax[0].set(xlabel="x [mm]", ylabel="y [mm]", title="Sensor path, top view", aspect="equal")
    ax[1].set(xlabel="radius [mm]", ylabel="z [mm]", title="Sensor path, radius and height", xlim=(0, 210))
    ax[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out, dpi=90)
    plt.close(fig)


def plot_forces(forces, out):
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for media, by_speed in forces.items():
        speeds = sorted(by_speed)
        ax.plot(speeds, [by_speed[s][0] for s in speeds], "o-", label=media)
    ax.set(xlabel="disc speed [min^-1]", ylabel="mean peak contact normal force [N]",
           title="Contact body of the force sensor")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out, dpi=90)
    plt.close(fig)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", default=str(ROOT / "results/validation"))
    p.add_argument("--media", nargs="+", default=["RS 11 G", "RS 07/15 ZS", "RS 10/15 S"])
    p.add_argument("--speeds", nargs="+", type=float, default=[120, 140, 160])
    p.add_argument("--mass", type=float, help="kg of media (default: the template's 30 kg)")
    p.add_argument("--duration", type=float, help="s measured after the drop (default: the template's)")
    p.add_argument("--spin-up", type=float, help="s of disc before the drop (default: the template's)")
    p.add_argument("--stiffness-factor", type=float,
                   help="f_k of the runs (default: dem.yaml's); a bed of a few kg needs 0.01, or the sensor "
                        "presses media half their size into the disc (as on the diagnosis machine)")
    p.add_argument("--report-only", action="store_true", help="reuse runs already in the output folder")
    args = p.parse_args()
    out = pathlib.Path(args.out)
    runs, forces, whole = {}, {}, {}
    for media in args.media:
        for speed in args.speeds:
            folder = out / f"{slug(media)}-{speed:g}"
            folder.mkdir(parents=True, exist_ok=True)
            if args.report_only and (folder / "summary.txt").exists():
                print(f"using the earlier run in {folder}", flush=True)
            else:
                cfg = write_config(folder, media, speed, args)
                print(f"running {media} at {speed:g} min^-1 -> {folder}", flush=True)
                subprocess.run([str(RUNNER), str(cfg), "--out", str(folder), "--no-bag"], check=True)
            runs[(media, speed)] = folder
            forces.setdefault(media, {})[speed] = region_force(folder, "contact_body")
            whole.setdefault(media, {})[speed] = region_force(folder)
    plot_flow(runs, out / "flow_field.png")
    plot_paths(runs, out / "sensor_path.png")
    plot_forces(forces, out / "forces_vs_speed.png")

    lines = ["# Validation report: machine model", "",
             f"Media {', '.join(args.media)}; disc speeds {', '.join(f'{s:g}' for s in args.speeds)} min^-1; "
             f"{args.mass if args.mass is not None else 30:g} kg of media"
             + (f", f_k = {args.stiffness_factor:g}" if args.stiffness_factor is not None else "")
             + (f", {args.spin_up:g} s of disc before the drop" if args.spin_up is not None else "")
             + (f", {args.duration:g} s measured after it" if args.duration is not None else "") + ".", "",
             "| media | speed [min^-1] | contacts on the contact body | mean peak F_n there [N] "
             "| contacts on the whole sensor | mean peak F_n [N] | bed top at centre / wall [mm] |",
             "|---|---|---|---|---|---|---|"]
    for (media, speed), folder in runs.items():
        f, n = forces[media][speed]
        fw, nw = whole[media][speed]
        s = read_summary(folder)
        lines.append(f"| {media} | {speed:g} | {n} | {f:.3f} | {nw} | {fw:.3f} | "
                     f"{1e3 * s.get('bed_top_centre_m', float('nan')):.0f} / {1e3 * s.get('bed_top_wall_m', float('nan')):.0f} |")
    for title, table in (("on the contact body", forces), ("on the whole sensor", whole)):
        lines += ["", f"Forces {title} grow with disc speed:"]
        for media, by_speed in table.items():
            values = [by_speed[s][0] for s in sorted(by_speed)]
            counts = [by_speed[s][1] for s in sorted(by_speed)]
            rising = all(b > a for a, b in zip(values, values[1:]))
            verdict = "no contacts" if 0 in counts else "yes" if rising else "NO"
            lines.append(f"- {media}: {verdict} ({', '.join(f'{v:.3f}' for v in values)} N)")
    mean = {m: sum(v[0] for v in by.values()) / len(by) for m, by in forces.items()}
    order = " > ".join(sorted(mean, key=mean.get, reverse=True))
    lines += ["", f"Order of the mean contact normal force across media types (as found, not tuned): {order}", "",
              "![flow field](flow_field.png)", "", "![sensor path](sensor_path.png)", "",
              "![forces vs speed](forces_vs_speed.png)", ""]
    (out / "report.md").write_text("\n".join(lines))
    print(out / "report.md")


if __name__ == "__main__":
    sys.exit(main())
