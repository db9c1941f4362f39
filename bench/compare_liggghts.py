#!/usr/bin/python3
"""Side-by-side speed comparison with LIGGGHTS 3.8 on the case of /work/shared/bench/CASE.md
("cdf-spheres"), in one run: for every N and core count, this engine (vf_bench_spheres, threads) and
LIGGGHTS (mpirun ranks, input files written here from the same parameters) run alternately; prints
particle-steps per second of the timed phase for each, their ratio, where the ratio comes from (ns per
particle-step of the pair forces, the neighbour list, and the walls with the rest, from each code's
own timers), and checks that both ran the same physics: mean speed and kinetic energy at the end
within 10 %, each averaged over the samples of the last half of the timed phase (vf_bench_spheres
says which steps; LIGGGHTS prints the same samples by thermo output), since one snapshot of the
17,000-sphere bed fluctuates by more than that.

usage: /usr/bin/python3 bench/compare_liggghts.py [--n 5000 17000] [--cores 1 2] [--scale S]
                                                  [--meshes DIR] [--out DIR] [--repeat R]
LIGGGHTS is the Debian package `liggghts` (a benchmark peer only: not installed by the set-up).
Run it on a quiet machine: with 2 cores, any other load ruins the 2-core figures.
"""
import argparse
import math
import pathlib
import random
import re
import shutil
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
BENCH = ROOT / "build/devel/lib/virtual_finishing/vf_bench_spheres"

# The case, as CASE.md fixes it (vf_bench_spheres holds the same values).
DIAMETER = 0.011          # m
DENSITY = 2520.0          # kg/m^3
LATTICE = 0.0116          # m
FILL_RADIUS = 0.194       # m
FIRST_LAYER_Z = 0.0058    # m
JITTER = 0.0002           # m
VELOCITY_SIGMA = 0.05     # m/s
TIMESTEP = 1.4e-5         # s
DISC_RPM = 140.0          # min^-1
SKIN = 0.00275            # m (0.25 d)
PAIRS = {"ss": (4.4e5, 0.72, 0.41), "sw": (1379.0, 0.76, 0.93)}  # k_n = k_t (N/m), e, mu
STEPS = (14000, 28000, 20000)  # settle, spin-up, timed
STATE_INTERVALS = 20      # the timed phase's state samples, as vf_bench_spheres takes them


def zeta(e):
    return -math.log(e) / math.sqrt(math.pi ** 2 + math.log(e) ** 2)


def lattice(n, seed=1):
    """The lowest n sites of the simple-cubic lattice inside r <= FILL_RADIUS, jittered."""
    rng = random.Random(seed)
    k = int(FILL_RADIUS / LATTICE)
    layer = [(i * LATTICE, j * LATTICE) for i in range(-k, k + 1) for j in range(-k, k + 1)
             if math.hypot(i * LATTICE, j * LATTICE) <= FILL_RADIUS]
    sites = []
    z = FIRST_LAYER_Z
    while len(sites) < n:
        for x, y in layer:
            if len(sites) == n:
                break
            sites.append((x + rng.uniform(-JITTER, JITTER), y + rng.uniform(-JITTER, JITTER),
                          z + rng.uniform(-JITTER, JITTER)))
        z += LATTICE
    vel = [tuple(rng.gauss(0.0, VELOCITY_SIGMA) for _ in range(3)) for _ in range(n)]
    return sites, vel


def write_liggghts(folder, n, meshes, scale, seed):
    folder.mkdir(parents=True, exist_ok=True)
    # LIGGGHTS 3.8 (Debian) crashes reading the meshes from the read-only shared folder: copy them.
    for name in ("wall.stl", "disc.stl"):
        shutil.copyfile(pathlib.Path(meshes) / name, folder / name)
    sites, vel = lattice(n, seed)
    top = max(s[2] for s in sites) + 0.05
    with open(folder / "spheres.data", "w") as f:
        f.write("cdf-spheres, %d spheres (CASE.md)\n\n%d atoms\n2 atom types\n\n" % (n, n))
        f.write("-0.21 0.21 xlo xhi\n-0.21 0.21 ylo yhi\n-0.01 %.4f zlo zhi\n\nAtoms\n\n" % max(0.31, top))
        for i, (x, y, z) in enumerate(sites, 1):
            f.write("%d 1 %.6g %.6g %.9g %.9g %.9g\n" % (i, DIAMETER, DENSITY, x, y, z))
        f.write("\nVelocities\n\n")
        for i, (vx, vy, vz) in enumerate(vel, 1):
            f.write("%d %.9g %.9g %.9g 0 0 0\n" % (i, vx, vy, vz))
    mass = DENSITY * math.pi / 6.0 * DIAMETER ** 3
    k_ss, e_ss, mu_ss = PAIRS["ss"]
    k_sw, e_sw, mu_sw = PAIRS["sw"]
    # gamman = 2 zeta sqrt(k_n / m_eff) (absolute_damping off: LIGGGHTS multiplies it by m_eff).
    g_ss = 2.0 * zeta(e_ss) * math.sqrt(k_ss / (0.5 * mass))
    g_sw = 2.0 * zeta(e_sw) * math.sqrt(k_sw / mass)
    settle, spin, timed = (max(1, math.floor(s * scale + 0.5)) for s in STEPS)  # as vf_bench_spheres rounds
    # `limitForce on`: the normal force is never attractive (CASE.md). LIGGGHTS's default lets the
    # damping pull a separating pair together, which dissipates more than this engine's law does.

    def matrix(ss, sw):  # types: 1 spheres, 2 walls
        return "%g %g %g %g" % (ss, sw, sw, sw)

    (folder / "in.cdf").write_text(f"""# cdf-spheres (CASE.md), written by bench/compare_liggghts.py
atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
processors * * 1
read_data spheres.data
neighbor {SKIN} bin
neigh_modify delay 0 every 1 check yes
fix m1 all property/global kn peratomtypepair 2 {matrix(k_ss, k_sw)}
fix m2 all property/global kt peratomtypepair 2 {matrix(k_ss, k_sw)}
fix m3 all property/global gamman peratomtypepair 2 {matrix(g_ss, g_sw)}
fix m4 all property/global gammat peratomtypepair 2 0 0 0 0
fix m5 all property/global coefficientFriction peratomtypepair 2 {matrix(mu_ss, mu_sw)}
pair_style gran model hooke/stiffness tangential history limitForce on
pair_coeff * *
timestep {TIMESTEP}
fix gravi all gravity 9.81 vector 0.0 0.0 -1.0
fix wall all mesh/surface file wall.stl type 2
fix disc all mesh/surface file disc.stl type 2
fix walls all wall/gran model hooke/stiffness tangential history mesh n_meshes 2 meshes wall disc limitForce on
fix integr all nve/sphere
compute tke all ke
compute rke all erotate/sphere
variable speed atom sqrt(vx*vx+vy*vy+vz*vz)
variable vtan atom (x*vy-y*vx)/sqrt(x*x+y*y+1e-30)
compute vmean all reduce ave v_speed
compute vtmean all reduce ave v_vtan
compute zmax all reduce max z
variable ke equal c_tke+c_rke
thermo_style custom step atoms c_vmean c_vtmean v_ke c_rke c_zmax
thermo_modify lost ignore norm no
thermo 1000000
run {settle}
fix spin all move/mesh mesh disc rotate origin 0. 0. 0. axis 0. 0. 1. period {60.0 / DISC_RPM}
run {spin}
thermo {max(1, timed // STATE_INTERVALS)}
run {timed}
""")
    return timed


def run_liggghts(folder, cores, averaged_from):
    """The timed run's loop time, its state averaged over the thermo rows from its step
    averaged_from on, and its timer breakdown."""
    exe = shutil.which("liggghts") or shutil.which("lmp_auto")
    cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(cores), exe, "-in", "in.cdf",
           "-log", "log.liggghts", "-echo", "none", "-screen", "screen.txt"]  # "-screen none" crashes its mesh import
    r = subprocess.run(cmd, cwd=folder, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    log = (folder / "log.liggghts").read_text() if (folder / "log.liggghts").exists() else ""
    if r.returncode != 0 or "Loop time" not in log:
        raise RuntimeError("LIGGGHTS failed in %s:\n%s\n%s" % (folder, r.stdout[-2000:], log[-2000:]))
    loop = [float(m) for m in re.findall(r"Loop time of ([0-9.eE+-]+) on", log)][-1]
    # The timed run's thermo rows: those after its header, the last "Step Atoms ..." line.
    header = [m.end() for m in re.finditer(r"^\s*Step\s+Atoms.*$", log, re.M)]
    if len(header) < 3:
        raise RuntimeError("LIGGGHTS's log in %s has thermo headers for %d runs, not 3" % (folder, len(header)))
    timed_rows = log[header[-1]:log.rfind("Loop time")]
    rows = [[float(x) for x in row] for row in re.findall(
        r"^\s*(\d+)\s+(\d+)\s+([0-9.eE+-]+)\s+([0-9.eE+-]+)\s+([0-9.eE+-]+)\s+([0-9.eE+-]+)\s+([0-9.eE+-]+)\s*$",
        timed_rows, re.M)]
    if not rows:
        raise RuntimeError("LIGGGHTS's log in %s has no thermo rows for the timed run" % folder)
    first = rows[0][0]
    window = [row[2:] for row in rows if row[0] - first >= averaged_from]  # without step and atoms
    v, vt, ke, rke, zmax = (sum(col) / len(window) for col in zip(*window))
    # The timed run's breakdown, from its block after the last "Loop time" (a timer of an earlier
    # run is not added in): Pair, Neigh, and the rest (Comm, Outpt, Modfy where `modify_timing on`
    # splits the fixes out, and Other, which holds the mesh walls, the integration and the other
    # fixes), in seconds.
    timed = log[log.rfind("Loop time"):]
    part = {}
    for name in ("Pair", "Neigh", "Comm", "Outpt", "Modfy", "Other"):
        found = re.findall(r"^%s\s+time \(%%\) = ([0-9.eE+-]+)" % name, timed, re.M)
        if found:
            part[name] = float(found[-1])
    if "Pair" not in part or "Neigh" not in part:
        raise RuntimeError("LIGGGHTS's log in %s has no Pair or Neigh time" % folder)
    parts = {"pair": part["Pair"], "neighbour list": part["Neigh"],
             "walls and the rest": sum(t for name, t in part.items() if name not in ("Pair", "Neigh"))}
    return loop, {"speed": v, "tangential": vt, "ke": ke, "rot_ke": rke, "z_max": zmax, "samples": len(window)}, parts


def run_engine(folder, n, threads, scale, meshes, seed):
    cmd = [str(BENCH), "--n", str(n), "--threads", str(threads), "--scale", str(scale), "--meshes", str(meshes),
           "--seed", str(seed)]
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    (folder / "vf_bench_spheres.txt").write_text(r.stdout)  # beside LIGGGHTS's log.liggghts
    if r.returncode != 0:
        raise RuntimeError("vf_bench_spheres failed:\n" + r.stdout[-3000:])
    rate = float(re.search(r"TIMED\s+\d+ steps\s+[0-9.]+ s\s+-> ([0-9.eE+-]+) particle-steps/s", r.stdout).group(1))
    m = re.search(r"state averaged over timed steps (\d+)-\d+ \((\d+) samples\): mean speed ([0-9.eE+-]+) m/s, "
                  r"mean tangential ([0-9.eE+-]+) m/s, KE ([0-9.eE+-]+) J \(rot ([0-9.eE+-]+) J\)", r.stdout)
    p = re.search(r"PARTS\s+ns per particle-step: pair ([0-9.]+), neighbour list ([0-9.]+), walls ([0-9.]+), "
                  r"other ([0-9.]+)", r.stdout)
    parts = {"pair": float(p.group(1)), "neighbour list": float(p.group(2)),
             "walls and the rest": float(p.group(3)) + float(p.group(4))}  # ns per particle-step
    return rate, {"averaged_from": int(m.group(1)), "samples": int(m.group(2)), "speed": float(m.group(3)),
                  "tangential": float(m.group(4)), "ke": float(m.group(5)), "rot_ke": float(m.group(6))}, parts


def mean_and_spread(values):
    """Mean and sample standard deviation (None for one value)."""
    m = sum(values) / len(values)
    if len(values) < 2:
        return m, None
    return m, math.sqrt(sum((v - m) ** 2 for v in values) / (len(values) - 1))


def same_physics(n, cores, states):
    """CASE.md's check on the realisations of one setting: the two codes' means of mean speed and
    kinetic energy within 10 %. Each realisation starts from its own fill, so the spread of one
    code's realisations shows how far apart two runs of the same physics can end."""
    agree = True
    parts = []
    for q, name, unit in (("speed", "mean speed", "m/s"), ("ke", "KE", "J")):
        (m_e, sd_e), (m_l, sd_l) = (mean_and_spread([s[code][q] for s in states]) for code in (0, 1))
        agree = agree and abs(m_e - m_l) <= 0.10 * abs(m_l)
        spread = lambda sd, m: "" if sd is None else " +- %.0f %%" % (100.0 * sd / m)
        parts.append("%s %.4g%s / %.4g%s %s (%+.0f %%)" % (name, m_e, spread(sd_e, m_e), m_l, spread(sd_l, m_l), unit,
                                                       100.0 * (m_e / m_l - 1.0)))
    line = "N %6d  cores %d  physics check, this engine / LIGGGHTS over %d realisation(s): %s:  %s" % (
        n, cores, len(states), ", ".join(parts), "same physics" if agree else "DIFFERENT PHYSICS (> 10 %)")
    if not agree and len(states) == 1:
        line += "\n    one realisation each: two fills of the same code can end further apart than 10 % (--repeat 3)"
    return agree, line


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--n", type=int, nargs="+", default=[5000, 17000])
    p.add_argument("--cores", type=int, nargs="+", default=[1, 2])
    p.add_argument("--scale", type=float, default=1.0, help="multiplies the step counts (0.05: smoke run)")
    p.add_argument("--meshes", default="/work/shared/bench/meshes")
    p.add_argument("--out", default=str(ROOT / "results/bench_liggghts"))
    p.add_argument("--repeat", type=int, default=1,
                   help="alternating pairs of runs per setting, each from its own fill (realisation r: seed r in both codes)")
    a = p.parse_args()
    if a.repeat < 1:
        p.error("--repeat needs at least 1")
    if not (shutil.which("liggghts") or shutil.which("lmp_auto")) or not shutil.which("mpirun"):
        sys.exit("compare_liggghts: LIGGGHTS is not installed (apt-get install liggghts); it is a benchmark peer only")
    if not BENCH.exists():
        sys.exit("compare_liggghts: build vf_bench_spheres first (scripts/build.sh vf_bench_spheres)")
    meshes = pathlib.Path(a.meshes).resolve()
    out = pathlib.Path(a.out)
    lines = []
    ok = True
    for n in a.n:
        for cores in a.cores:
            states = []  # (this engine, LIGGGHTS) per realisation
            for seed in range(1, a.repeat + 1):
                folder = out / ("N%d_p%d_r%d" % (n, cores, seed))
                timed = write_liggghts(folder, n, meshes, a.scale, seed)
                rate_e, state_e, parts_e = run_engine(folder, n, cores, a.scale, meshes, seed)
                loop, state_l, parts_l = run_liggghts(folder, cores, state_e["averaged_from"])
                rate_l = n * timed / loop
                states.append((state_e, state_l))
                line = ("N %6d  cores %d  run %d:  this engine %.3g  LIGGGHTS %.3g particle-steps/s  ratio %.2f   "
                        "mean speed %.4f / %.4f m/s, KE %.4g / %.4g J (means of %d / %d samples from timed step %d on)" %
                        (n, cores, seed, rate_e, rate_l, rate_e / rate_l, state_e["speed"], state_l["speed"],
                         state_e["ke"], state_l["ke"], state_e["samples"], state_l["samples"], state_e["averaged_from"]))
                # Where the ratio comes from: wall-clock ns per particle-step of each part, both codes.
                ns_l = {k: 1e9 * v / (n * timed) for k, v in parts_l.items()}
                line += "\n    ns per particle-step, this engine / LIGGGHTS: " + ", ".join(
                    "%s %.1f / %.1f (%.2f)" % (k, parts_e[k], ns_l[k], ns_l[k] / parts_e[k] if parts_e[k] > 0 else 0.0)
                    for k in parts_e)
                print(line, flush=True)
                lines.append(line)
            agree, line = same_physics(n, cores, states)
            ok = ok and agree
            print(line, flush=True)
            lines.append(line)
    (out / "summary.txt").write_text("\n".join(lines) + "\n")
    print("summary: %s" % (out / "summary.txt"))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
