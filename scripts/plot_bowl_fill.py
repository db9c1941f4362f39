"""Plots a bowl_fill result folder: bed.png with the time series and the final bed.

usage: /usr/bin/python3 scripts/plot_bowl_fill.py RESULT_DIR
"""
import csv
import math
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]} if rows else {}


def main():
    folder = pathlib.Path(sys.argv[1])
    series = read_csv(folder / "timeseries.csv")
    state = read_csv(folder / "final_state.csv")
    fig, ax = plt.subplots(2, 2, figsize=(11, 8))
    t = series["time_s"]
    ax[0][0].plot(t, series["mean_speed_m_s"], label="mean speed")
    ax[0][0].plot(t, series["mean_tangential_speed_m_s"], label="mean tangential speed (disc sense)")
    ax[0][0].set(xlabel="time [s]", ylabel="speed [m/s]", title="Media speed")
    ax[0][0].legend()
    ax[0][1].plot(t, [1e3 * z for z in series["com_height_m"]], label="centre of mass")
    ax[0][1].plot(t, [1e3 * z for z in series["max_height_m"]], label="highest sphere")
    ax[0][1].set(xlabel="time [s]", ylabel="height [mm]", title="Bed height")
    ax[0][1].legend()
    x = [1e3 * v for v in state["x_m"]]
    y = [1e3 * v for v in state["y_m"]]
    z = [1e3 * v for v in state["z_m"]]
    r = [math.hypot(a, b) for a, b in zip(x, y)]
    speed = [math.sqrt(a * a + b * b + c * c) for a, b, c in zip(state["vx_m_s"], state["vy_m_s"], state["vz_m_s"])]
    top = ax[1][0].scatter(x, y, c=speed, s=6, cmap="viridis")
    ax[1][0].add_patch(plt.Circle((0, 0), 200, fill=False, color="k"))
    ax[1][0].set(xlabel="x [mm]", ylabel="y [mm]", title="Final bed, top view", aspect="equal",
                 xlim=(-210, 210), ylim=(-210, 210))
    fig.colorbar(top, ax=ax[1][0], label="speed [m/s]")
    ax[1][1].scatter(r, z, c=speed, s=6, cmap="viridis")
    ax[1][1].set(xlabel="radius [mm]", ylabel="z [mm]", title="Final bed, side view (all azimuths)",
                 xlim=(0, 210), ylim=(-10, 150))
    fig.suptitle(f"bowl_fill: {len(x)} media spheres, disc turning, t = {t[-1]:.2f} s")
    fig.tight_layout()
    out = folder / "bed.png"
    fig.savefig(out, dpi=90)
    print(out)


if __name__ == "__main__":
    main()
