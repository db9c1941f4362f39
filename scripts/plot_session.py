"""Plots what a session bag recorded: the force sensor's signal and the predicted dRa map.

usage: /usr/bin/python3 scripts/plot_session.py BAG [--out DIR]
       [--sensor-config config/sensor.yaml] [--predictor-config config/predictor.yaml]

Reads BAG (written by vf_run or recorded from a live session) with the rosbag API and writes into
DIR (default: the bag's folder):
  sensor_force.png  the force from /sensor/samples (counts * newton_per_count, N) against the
                    simulated time, the threshold sensor.threshold_n of the sensor config, and the
                    contacts of /sensor/contacts (their span shaded, their peak force marked);
  dra_map.png       the dRa layer of the last /predictor/maps map of region measured_face, as an
                    image over x_w and y (mm) of the face;
  dra_profile.png   dRa along x_w: per column, the area-weighted mean contact intensity
                    (sum of work / (dt_c * sum of area), as in profile_*.csv) put through the power
                    law dRa = min(max_dra_percent, coefficient * I_c^exponent) of the predictor
                    config (the dRa_percent of profile_*.csv); the plain mean of the dRa layer per
                    column is drawn dashed for comparison (smaller where few cells are hit: the
                    law is concave and each cell is capped at max_dra_percent).
With maps of several workpieces the map and profile files get the frame's name
(dra_map_workpiece_0.png, ...). A bag without sensor samples or maps gets no such plot (it says
so). Prints the files it wrote; exits 1 with a message for a missing, corrupt or unindexed bag.
Needs Debian's python3-rosbag, python3-matplotlib, python3-yaml (use /usr/bin/python3).
"""
import argparse
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import yaml  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
REGION = "measured_face"
PREDICTOR_DEFAULTS = {"coefficient": 61.315, "exponent": 0.153, "max_dra_percent": 100.0}


def fail(message):
    print(f"plot_session: {message}", file=sys.stderr)
    sys.exit(1)


def config_section(path, section):
    try:
        with open(path) as f:
            data = yaml.safe_load(f) or {}
    except (OSError, yaml.YAMLError) as e:
        fail(f"{path}: {e}")
    if not isinstance(data.get(section), dict):
        fail(f"{path}: no '{section}' section")
    return data[section]


def read_bag(path):
    """The sensor samples, sensor contacts and maps of the bag (one pass)."""
    import rosbag  # Debian python3-rosbag

    samples, contacts, maps = [], [], []
    topics = {"/sensor/samples": samples, "/sensor/contacts": contacts, "/predictor/maps": maps}
    try:
        with rosbag.Bag(str(path)) as bag:
            for topic, msg, _ in bag.read_messages(topics=list(topics)):
                topics[topic].append(msg)
    except rosbag.ROSBagUnindexedException:
        fail(f"{path}: the bag is not indexed (recording cut short?): try `rosbag reindex {path}`")
    except Exception as e:  # ROSBagException, ROSBagFormatException, struct / decompression errors
        fail(f"{path}: cannot read the bag: {type(e).__name__}: {e}")
    return samples, [c for m in contacts for c in m.contacts], maps


def force_trace(samples):
    """Times (s) and forces (N) of all samples, in time order."""
    samples = sorted(samples, key=lambda m: m.header.stamp.to_sec())
    t = [m.header.stamp.to_sec() + np.arange(len(m.counts)) / m.sample_rate for m in samples]
    f = [np.frombuffer(m.counts, dtype=np.uint16) if isinstance(m.counts, bytes) else np.asarray(m.counts)
         for m in samples]
    f = [c.astype(float) * m.newton_per_count for c, m in zip(f, samples)]
    return np.concatenate(t), np.concatenate(f)


def envelope(t, f, bins=4000):
    """Min/max of each of `bins` slices: a long trace drawn fast without losing its peaks."""
    if len(t) <= 2 * bins:
        return t, f
    edges = np.linspace(0, len(t), bins + 1).astype(int)
    lo, hi = np.minimum.reduceat(f, edges[:-1]), np.maximum.reduceat(f, edges[:-1])
    tt = np.repeat(t[edges[:-1]], 2)
    ff = np.empty(2 * bins)
    ff[0::2], ff[1::2] = lo, hi
    return tt, ff


def plot_sensor(samples, contacts, threshold, out):
    t, f = force_trace(samples)
    fig, ax = plt.subplots(figsize=(10, 4))
    ax.plot(*envelope(t, f), lw=0.6, color="tab:blue", label="sensor force")
    ax.axhline(threshold, color="tab:red", ls="--", lw=1, label=f"threshold {threshold:g} N")
    for c in contacts:
        ax.axvspan(c.start_time, c.start_time + c.duration, color="tab:orange", alpha=0.3, lw=0)
    if contacts:
        ax.plot([c.start_time + 0.5 * c.duration for c in contacts], [c.peak_force for c in contacts], "v",
                color="tab:orange", ms=5, label=f"detected contacts ({len(contacts)})")
    ax.set_xlabel("simulated time (s)")
    ax.set_ylabel("force (N)")
    ax.set_title(f"Force sensor: {len(t)} samples at {samples[0].sample_rate:g} Hz")
    ax.legend(loc="upper right")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def layers(m):
    return {l.name: np.asarray(l.values, dtype=float).reshape(m.rows, m.columns) for l in m.layers}


def plot_map(m, out):
    L = layers(m)
    dra = np.where(L["area"] > 0, L["dRa"], np.nan)
    h = m.cell_size * 1e3
    y0 = m.origin.position.y * 1e3
    fig, ax = plt.subplots(figsize=(6, 5))
    im = ax.imshow(dra, origin="lower", cmap="viridis", vmin=0, vmax=100, interpolation="nearest",
                   extent=(0, m.columns * h, y0, y0 + m.rows * h))
    fig.colorbar(im, ax=ax, label="predicted dRa (%)")
    ax.set_xlabel("x_w (mm)")
    ax.set_ylabel("y (mm, body frame)")
    ax.set_title(f"{m.header.frame_id} {m.region}: t = {m.header.stamp.to_sec():.3f} s, "
                 f"dt_c = {m.interval:.3f} s")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def plot_profile(m, law, out):
    L = layers(m)
    area = L["area"].sum(axis=0)
    has = area > 0
    intensity = np.where(has, L["work"].sum(axis=0) / (m.interval * np.where(has, area, 1.0)), np.nan)
    dra_law = np.minimum(law["max_dra_percent"], law["coefficient"] * intensity ** law["exponent"])
    weights = np.where(L["area"] > 0, 1.0, 0.0)
    dra_mean = np.where(has, (L["dRa"] * weights).sum(axis=0) / np.maximum(weights.sum(axis=0), 1), np.nan)
    x = (np.arange(m.columns) + 0.5) * m.cell_size * 1e3
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(x, dra_law, "o-", label=f"power law of the column's mean I_c ({law['coefficient']:g} I^{law['exponent']:g}), as profile CSV")
    ax.plot(x, dra_mean, "s--", ms=3, alpha=0.6, label="mean of the dRa layer per column")
    ax.set_xlabel("x_w (mm)")
    ax.set_ylabel("predicted dRa (%)")
    ax.set_ylim(0, 135)  # room for the legend above 100 %
    ax.set_yticks(range(0, 101, 20))
    ax.set_title(f"{m.header.frame_id} {m.region}: dRa along x_w, t = {m.header.stamp.to_sec():.3f} s")
    ax.legend(loc="upper left", fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("bag", type=pathlib.Path)
    p.add_argument("--out", type=pathlib.Path, help="folder for the PNGs (default: the bag's folder)")
    p.add_argument("--sensor-config", type=pathlib.Path, default=ROOT / "config" / "sensor.yaml")
    p.add_argument("--predictor-config", type=pathlib.Path, default=ROOT / "config" / "predictor.yaml")
    a = p.parse_args()
    if not a.bag.is_file():
        fail(f"{a.bag}: no such file")
    out = a.out or a.bag.resolve().parent
    out.mkdir(parents=True, exist_ok=True)
    samples, contacts, maps = read_bag(a.bag)
    written = []

    if any(len(m.counts) for m in samples):
        threshold = float(config_section(a.sensor_config, "sensor")["threshold_n"])
        plot_sensor(samples, contacts, threshold, out / "sensor_force.png")
        written.append(out / "sensor_force.png")
    else:
        print(f"plot_session: {a.bag}: no /sensor/samples: no sensor_force.png")

    last = {}  # frame -> last map of the region
    for m in maps:
        if m.region == REGION and {"area", "work", "dRa"} <= {l.name for l in m.layers}:
            last[m.header.frame_id] = m
    if last:
        law = {**PREDICTOR_DEFAULTS, **config_section(a.predictor_config, "predictor")}
        for frame, m in sorted(last.items()):
            suffix = "" if len(last) == 1 else f"_{frame}"
            plot_map(m, out / f"dra_map{suffix}.png")
            plot_profile(m, law, out / f"dra_profile{suffix}.png")
            written += [out / f"dra_map{suffix}.png", out / f"dra_profile{suffix}.png"]
    else:
        print(f"plot_session: {a.bag}: no /predictor/maps map of region {REGION}: no dra_map.png, dra_profile.png")

    for f in written:
        print(f)


if __name__ == "__main__":
    main()
