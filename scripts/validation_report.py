"""Validation report of the machine model (issue 3): runs the force sensor in 30 kg of each
media type at 120, 140 and 160 min^-1 and writes report.md with PNG plots of the flow field,
the sensor's path and the contact forces against disc speed.

usage: /usr/bin/python3 scripts/validation_report.py [--out DIR] [--media NAME ...]
                                                   [--speeds 120 140 160] [--mass KG] [--duration S]
                                                   [--spin-up S] [--stiffness-factor F] [--windows N]
                                                   [--report-only]

Forces are reported twice: every DEM contact on the contact body (no threshold), and what the
emulated instrument measures (config/sensor.yaml: 0.3 N threshold, simultaneous contacts merged),
in N measurement windows that split the time after the drop as the study's six 30 s measurements
split its process time. The first window holds the sensor's fall into the bed and is left out
of the means.

Long: the first run of each media type pours and settles its fill (saved under results/fills and
reused); each run then simulates spin-up and the measurement window. Every run is an ordinary
machine config written into the output folder, so any of them can be rerun with vf_run.
"""
import argparse
import csv
import math
import pathlib
import subprocess
import statistics
import sys

import yaml

from machine_config import write_machine_config

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
RUNNER = ROOT / "build/devel/lib/virtual_finishing/vf_run"


def slug(text):
    return "".join(c if c.isalnum() else "_" for c in text)


def write_config(folder, media, speed, args):
    """The run's machine config; returns its path and its measured duration (s)."""
    changes = {"media": media, "disc_speed_rpm": speed}
    if args.mass is not None:
        changes["media_mass"] = args.mass
    if args.duration is not None:
        changes["duration"] = args.duration
    if args.spin_up is not None:
        changes["spin_up_time"] = args.spin_up
    dem = {} if args.stiffness_factor is None else {"stiffness_factor": args.stiffness_factor}
    path = write_machine_config(folder / "config.yaml", dem_overrides=dem, **changes)
    return path, yaml.safe_load(path.read_text())["machine"]["duration"]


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


def stop_note(folder):
    """The summary's lines on where a run that stopped early stopped, what its figures cover and,
    for an unstable one, the error (None for a run that ran to its end)."""
    lines = (folder / "summary.txt").read_text().splitlines()
    stop = next((line for line in lines if line.startswith("stopped ")), None)
    error = next((line for line in lines if line.startswith("unstable run at ")), None)
    return stop and stop + (f". The error: {error}" if error else "")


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


def sensor_windows(folder):
    """The instrument's measurement windows of one run (sensor_summary.csv rows)."""
    path = folder / "sensor_summary.csv"
    if not path.exists():
        return []
    return [{k: float(v) for k, v in row.items()} for row in read_csv(path)]


def path_stats(folder, windows):
    """Height and radius (mm) of the sensor centre after the first window: min, mean, max."""
    rows = read_csv(folder / "workpiece_path.csv")
    if not rows:
        return None
    t_from = windows[0]["end_s"] if windows else float(rows[0]["time_s"])
    rows = [r for r in rows if float(r["time_s"]) >= t_from] or rows
    z = [1e3 * float(r["z_m"]) for r in rows]
    radius = [1e3 * math.hypot(float(r["x_m"]), float(r["y_m"])) for r in rows]
    return [(min(v), statistics.mean(v), max(v)) for v in (z, radius)]


def window_stats(windows, key):
    """Mean and standard error over the windows after the first (the first holds the fall)."""
    values = [w[key] for w in windows[1:]]
    if not values:
        return float("nan"), float("nan")
    if len(values) == 1:  # one window after the fall: its figure, but no standard error
        return values[0], float("nan")
    return statistics.mean(values), statistics.stdev(values) / math.sqrt(len(values))


def with_error(mean, error, digits):
    """'mean +- error', or the mean alone, marked, when it comes from one window."""
    if math.isnan(error):
        return f"{mean:.{digits}f} (one window)"
    return f"{mean:.{digits}f} +- {error:.{digits}f}"


def ranked(force_by_media, speeds):
    """'A (0.600 N) > B (0.500 N), mean over 120, 160 min^-1': media types by force, highest first."""
    return (" > ".join(f"{m} ({force_by_media[m]:.3f} N)"
                       for m in sorted(force_by_media, key=force_by_media.get, reverse=True))
            + f", mean over {', '.join(f'{s:g}' for s in speeds)} min^-1")


def rises(by_speed):
    """Whether (mean, standard error) values by speed rise at every step, and by more than 2 errors."""
    speeds = sorted(by_speed)
    values = [by_speed[s] for s in speeds]
    if len(values) < 2:
        return "one speed only"
    if any(math.isnan(m) for m, _ in values):
        return "no data"
    if all(m == 0 for m, _ in values):
        return "no contacts"
    if not all(b[0] > a[0] for a, b in zip(values, values[1:])):
        return "NO"
    (lo, e_lo), (hi, e_hi) = values[0], values[-1]
    if math.isnan(e_lo) or math.isnan(e_hi):
        return "yes, but one window at some speed (no standard error there)"
    return "yes" if hi - lo > 2 * math.hypot(e_lo, e_hi) else "yes, within 2 standard errors"


def save(fig, out):
    fig.tight_layout()
    fig.savefig(out, dpi=90)
    plt.close(fig)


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
    save(fig, out)


def bowl_radius_mm(folder):
    """Wall radius of the run's machine (its machine file's bowl inner_diameter)."""
    machine_file = yaml.safe_load((folder / "config.yaml").read_text())["machine"]["machine"]
    return 500.0 * yaml.safe_load(pathlib.Path(machine_file).read_text())["bowl"]["inner_diameter"]


def plot_paths(runs, out):
    fig, ax = plt.subplots(1, 2, figsize=(11, 5))
    radius = max(bowl_radius_mm(folder) for folder in runs.values())
    for (media, speed), folder in runs.items():
        rows = read_csv(folder / "workpiece_path.csv")
        x = [1e3 * float(p["x_m"]) for p in rows]
        y = [1e3 * float(p["y_m"]) for p in rows]
        z = [1e3 * float(p["z_m"]) for p in rows]
        ax[0].plot(x, y, lw=0.8, label=f"{media}, {speed}")
        ax[1].plot([math.hypot(a, b) for a, b in zip(x, y)], z, lw=0.8)
    ax[0].add_patch(plt.Circle((0, 0), radius, fill=False, color="k"))
    ax[0].set(xlabel="x [mm]", ylabel="y [mm]", title="Sensor path, top view", aspect="equal")
    ax[1].set(xlabel="radius [mm]", ylabel="z [mm]", title="Sensor path, radius and height", xlim=(0, 1.05 * radius))
    ax[0].legend(fontsize=7)
    save(fig, out)


def plot_forces(forces, measured, out):
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.5))
    for media, by_speed in forces.items():
        speeds = sorted(by_speed)
        ax[0].plot(speeds, [by_speed[s][0] for s in speeds], "o-", label=media)
        for k, key in ((1, "mean_force_N"), (2, "contact_frequency_Hz")):
            stats = [measured[media][s][key] for s in speeds]
            # A single window has no standard error: drawn without a bar.
            ax[k].errorbar(speeds, [m for m, _ in stats], yerr=[0.0 if math.isnan(e) else e for _, e in stats],
                           fmt="o-", capsize=3, label=media)
    ax[0].set(xlabel="disc speed [min^-1]", ylabel="mean peak normal force [N]",
              title="Every DEM contact on the contact body")
    ax[1].set(xlabel="disc speed [min^-1]", ylabel="mean contact force [N]",
              title="Measured (0.3 N threshold), +- 1 standard error")
    ax[2].set(xlabel="disc speed [min^-1]", ylabel="contact frequency [Hz]", title="Measured contact frequency")
    ax[0].legend()
    save(fig, out)


def plot_windows(windows, out):
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.5))
    for (media, speed), rows in windows.items():
        if not rows:
            continue
        t = [0.5 * (w["start_s"] + w["end_s"]) - rows[0]["start_s"] for w in rows]
        ax[0].plot(t, [w["mean_force_N"] for w in rows], "o-", label=f"{media}, {speed:g}")
        ax[1].plot(t, [w["contact_frequency_Hz"] for w in rows], "o-")
    ax[0].set(xlabel="time after the drop [s]", ylabel="mean contact force [N]", title="Measured, per window")
    ax[1].set(xlabel="time after the drop [s]", ylabel="contact frequency [Hz]", title="Measured, per window")
    ax[0].legend(fontsize=7)
    save(fig, out)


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
    p.add_argument("--windows", type=int, default=6,
                   help="measurement windows the time after the drop is split into (default 6, as SPEC 7)")
    p.add_argument("--report-only", action="store_true", help="report the finished runs in the output folder and run nothing")
    args = p.parse_args()
    out = pathlib.Path(args.out)
    if args.windows < 2:
        p.error("--windows: at least 2 (the first holds the sensor's fall and is left out)")
    runs, forces, whole, windows, measured = {}, {}, {}, {}, {}
    for media in args.media:
        for speed in args.speeds:
            folder = out / f"{slug(media)}-{speed:g}"
            if args.report_only:
                if not (folder / "summary.txt").exists() or read_summary(folder).get("stopped_on_request"):
                    print(f"no finished run in {folder}: left out of the report", flush=True)
                    continue
                print(f"using the earlier run in {folder}", flush=True)
            else:
                folder.mkdir(parents=True, exist_ok=True)
                cfg, duration = write_config(folder, media, speed, args)
                print(f"running {media} at {speed:g} min^-1 -> {folder}", flush=True)
                (folder / "summary.txt").unlink(missing_ok=True)  # an earlier run's must not stand for this one
                done = subprocess.run([str(RUNNER), str(cfg), "--out", str(folder), "--no-bag",
                                       "--sensor-set", f"sensor.measurement_duration_s={duration / args.windows!r}",
                                       "--sensor-set", f"sensor.repetitions={args.windows}"])
                # An unstable run (status 3) has written what it ran: its row says where it stopped.
                if done.returncode == 3 and (folder / "summary.txt").exists() and \
                        read_summary(folder).get("stopped_unstable"):
                    print(f"{media} at {speed:g} min^-1 stopped unstable: its row covers the time it ran", flush=True)
                elif done.returncode != 0:
                    raise subprocess.CalledProcessError(done.returncode, done.args)
            runs[(media, speed)] = folder
            forces.setdefault(media, {})[speed] = region_force(folder, "contact_body")
            whole.setdefault(media, {})[speed] = region_force(folder)
            windows[(media, speed)] = sensor_windows(folder)
            measured.setdefault(media, {})[speed] = {
                key: window_stats(windows[(media, speed)], key) for key in ("mean_force_N", "contact_frequency_Hz")}
    plot_flow(runs, out / "flow_field.png")
    plot_paths(runs, out / "sensor_path.png")
    plot_forces(forces, measured, out / "forces_vs_speed.png")
    plot_windows(windows, out / "sensor_windows.png")

    # The protocol the command gave; a report of finished runs has each run's own in its row instead.
    protocol_given = "" if args.report_only else (
        (f", {args.spin_up:g} s of disc before the drop" if args.spin_up is not None else "")
        + (f", {args.duration:g} s measured after it" if args.duration is not None else ""))
    lines = ["# Validation report: machine model", "",
             f"Media {', '.join(args.media)}; disc speeds {', '.join(f'{s:g}' for s in args.speeds)} min^-1; "
             f"{args.mass if args.mass is not None else 30:g} kg of media"
             + (f", f_k = {args.stiffness_factor:g}" if args.stiffness_factor is not None else "")
             + protocol_given + ".", "",
             "The instrument's figures are means over each run's measurement windows after the first "
             "(the first holds the sensor's fall into the bed), +- one standard error over the windows; "
             "each run's protocol is in its row (s of disc before the drop / s after it, windows).", "",
             "| media | speed [min^-1] | protocol | DEM contacts on the contact body | their mean peak F_n [N] "
             "| measured mean contact force [N] | measured contact frequency [Hz] "
             "| contacts on the whole sensor | their mean peak F_n [N] | bed top at centre / wall [mm] |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for (media, speed), folder in runs.items():
        f, n = forces[media][speed]
        fw, nw = whole[media][speed]
        mf, ef = measured[media][speed]["mean_force_N"]
        mq, eq = measured[media][speed]["contact_frequency_Hz"]
        s = read_summary(folder)
        machine = yaml.safe_load((folder / "config.yaml").read_text())["machine"]
        nan = float("nan")
        protocol = (f"{machine.get('spin_up_time', nan):g} / {machine.get('duration', nan):g}, "
                    f"{len(windows[(media, speed)])}")
        if s.get("stopped_unstable"):
            ran = s.get("simulated_seconds_since_disc_start", nan) - machine.get("spin_up_time", nan)
            protocol += f", stopped unstable {ran:.2f} s after the drop" if ran >= 0 else ", stopped unstable before the drop"
        lines.append(f"| {media} | {speed:g} | {protocol} | {n} | {f:.3f} | {with_error(mf, ef, 3)} | {with_error(mq, eq, 1)} "
                     f"| {nw} | {fw:.3f} | {1e3 * s.get('bed_top_centre_m', nan):.0f} / "
                     f"{1e3 * s.get('bed_top_wall_m', nan):.0f} |")
    stops = [(media, speed, note) for (media, speed), folder in runs.items() if (note := stop_note(folder))]
    if stops:
        lines += [""] + [f"- {media} at {speed:g} min^-1 {note}" for media, speed, note in stops]
    lines += ["", "Forces grow with disc speed (rising at every step; 'yes' when lowest to highest speed "
                  "differ by more than 2 standard errors):"]
    for media in measured:
        speeds = sorted(measured[media])
        dem = [forces[media][s][0] for s in speeds]
        dem_verdict = "one speed only" if len(speeds) < 2 else \
            "no contacts" if 0 in [forces[media][s][1] for s in speeds] else \
            "yes" if all(b > a for a, b in zip(dem, dem[1:])) else "NO"
        force = {s: measured[media][s]["mean_force_N"] for s in speeds}
        rate = {s: measured[media][s]["contact_frequency_Hz"] for s in speeds}
        lines += [f"- {media}, measured mean contact force: {rises(force)} "
                  f"({', '.join(f'{force[s][0]:.3f}' for s in speeds)} N)",
                  f"- {media}, measured contact frequency: {rises(rate)} "
                  f"({', '.join(f'{rate[s][0]:.1f}' for s in speeds)} Hz)",
                  f"- {media}, every DEM contact on the contact body: {dem_verdict} "
                  f"({', '.join(f'{v:.3f}' for v in dem)} N)"]
    # Compared at the speeds every media type ran, so that a missing run does not tilt the order.
    common = sorted(set.intersection(*(set(by) for by in measured.values()))) if measured else []
    mean = {m: statistics.mean(by[s]["mean_force_N"][0] for s in common) for m, by in measured.items()} if common else {}
    order = ranked(mean, common) if common else "no speed run by every media type"
    lines += ["", "Where the sensor went after its fall (its centre; bed top and bowl radius in the flow field below):", "",
              "| media | speed [min^-1] | height min / mean / max [mm] | radius min / mean / max [mm] |",
              "|---|---|---|---|"]
    for (media, speed), folder in runs.items():
        stats = path_stats(folder, windows[(media, speed)])
        if stats:
            (z0, z1, z2), (r0, r1, r2) = stats
            lines.append(f"| {media} | {speed:g} | {z0:.0f} / {z1:.0f} / {z2:.0f} | {r0:.0f} / {r1:.0f} / {r2:.0f} |")
    # Runs of different lengths are also compared on the one window they all have: the first after the fall.
    second = {m: statistics.mean(windows[(m, s)][1]["mean_force_N"] for s in common) for m in measured
              if all(len(windows[(m, s)]) > 1 for s in common)} if common else {}
    same_window = ranked(second, common) if second else "no such window"
    lines += ["", f"Order of the measured mean contact force across media types (as found, not tuned): {order}",
              f"- the same in window 2 alone, the first after the fall in every run: {same_window}", "",
              "![flow field](flow_field.png)", "", "![sensor path](sensor_path.png)", "",
              "![forces vs speed](forces_vs_speed.png)", "", "![measurement windows](sensor_windows.png)", ""]
    (out / "report.md").write_text("\n".join(lines))
    print(out / "report.md")


if __name__ == "__main__":
    sys.exit(main())
