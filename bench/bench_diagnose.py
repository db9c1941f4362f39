#!/usr/bin/python3
"""The proof of the diagnosis on concealed effects (issue 5): runs the full matrix of hidden truths
(every mechanism of the library at two strengths and several seeds, plus null cases) through
vf_diagnose_generate and, blind, vf_diagnose, and prints how often the concealed mechanism is ranked
first, the error of the recovered parameter, the fit before and after, and false alarms on nulls.

  bench/bench_diagnose.py [--out DIR] [--seeds N] [--nulls N] [--config FILE] [--settings "MEDIA:RPM,..."]
                          [--truth-blocks N] [--mechanisms NAME,...] [--quick]

The machine is reduced (the diagnosis config's baseline, config/experiments/diagnose_machine.yaml:
less media, short DEM runs); the output says how. Targets (issue 5): right mechanism first in >= 90 % of cases,
parameters within 25 %, after-fit error within the noise, <= 1 false alarm in 10 null cases.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import time

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(ROOT, "build", "devel", "lib", "virtual_finishing")

# Two strengths per mechanism, inside the library's ranges (config/diagnose.yaml).
STRENGTHS = {
    "hertz": [1.25, 1.5],
    "lubrication": [0.15, 0.3],
    "media_wear": [0.005, 0.01],
    "zero_offset": [-0.1, 0.1],
    "ringing": [0.12, 0.6],
    "fluid_abrasion": [0.15, 0.3],
    "sliding_work": [0.2, 0.5],
    "rolling_resistance": [0.03, 0.08],
    "fluid_drag": [0.01, 0.02],
}


def run(cmd, log):
    with open(log, "w") as f:
        r = subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT)
    if r.returncode != 0:
        sys.exit("failed (%d): %s, see %s" % (r.returncode, " ".join(cmd), log))


def read_truth(path):
    """The mechanisms of truth.yaml: [(name, value)]."""
    out = []
    for line in open(path):
        line = line.strip()
        if line.startswith("- {name:"):
            name = line.split("name:")[1].split(",")[0].strip()
            value = float(line.split("value:")[1].rstrip("}").strip())
            out.append((name, value))
    return out


def config_number(path, key):
    """The first `key: value` number in the YAML file at `path` (flat lookup: the keys used are unique)."""
    for line in open(path):
        parts = line.split("#")[0].strip().split(":")
        if len(parts) == 2 and parts[0].strip() == key:
            return float(parts[1])
    sys.exit("%s: no key %s" % (path, key))


def reduced_machine(config):
    """What the baseline's machine is, from the diagnosis config: its file, and a line naming the media
    mass, the bowl, the bodies in it and the length of a DEM run (the media are set per setting)."""
    with open(config) as f:
        path = os.path.join(os.path.dirname(os.path.abspath(config)), yaml.safe_load(f)["diagnose"]["baseline"])
    path = os.path.normpath(path)
    with open(path) as f:
        m = yaml.safe_load(f)["machine"]
    with open(os.path.join(os.path.dirname(path), m["machine"])) as f:
        bowl = yaml.safe_load(f)["bowl"]["inner_diameter"]
    types = [w["type"] for w in m.get("workpieces") or []]

    def bodies_of(kind):
        n = types.count(kind)
        if kind == "sensor":
            return "the sensor" if n == 1 else "%d sensors" % n
        return "%d %s workpiece%s" % (n, kind, "s" if n > 1 else "")

    named = [bodies_of(kind) for kind in sorted(set(types), key=types.index)]
    bodies = " and ".join([", ".join(named[:-1]), named[-1]] if len(named) > 1 else named) or "no workpiece"
    # The defaults are machine_setup.cpp's.
    line = "%g kg of media in the %g mm bowl with %s, %g s DEM runs" % (m.get("media_mass", 30.0), bowl * 1000,
                                                                       bodies, m.get("duration", 1.0))
    return os.path.relpath(path, ROOT), line


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=os.path.join(ROOT, "results", "bench_diagnose"))
    ap.add_argument("--config", default=os.path.join(ROOT, "config", "diagnose.yaml"))
    ap.add_argument("--seeds", type=int, default=2, help="replay seeds per mechanism and strength")
    ap.add_argument("--nulls", type=int, default=10, help="null cases")
    ap.add_argument("--settings", default="RS 11 G:120,RS 11 G:160")
    ap.add_argument("--truth-blocks", type=int, default=2,
                    help="sets of DEM runs for the truths, taken in turn by the seeds (each set costs "
                         "population_runs DEM runs per setting): the DEM realisation is the largest uncertainty")
    ap.add_argument("--mechanisms", default=",".join(STRENGTHS),
                    help="comma-separated mechanisms to conceal (default: the whole library)")
    ap.add_argument("--quick", action="store_true", help="one seed, one strength, two nulls")
    a = ap.parse_args()
    chosen = [m.strip() for m in a.mechanisms.split(",") if m.strip()]
    unknown = [m for m in chosen if m not in STRENGTHS]
    if unknown:
        sys.exit("--mechanisms: unknown %s (known: %s)" % (", ".join(unknown), ", ".join(STRENGTHS)))
    cases = []
    for name, strengths in STRENGTHS.items():
        if name not in chosen:
            continue
        for value in (strengths[-1:] if a.quick else strengths):
            for seed in range(1, (1 if a.quick else a.seeds) + 1):
                cases.append(([(name, value)], seed))
    for seed in range(1, (2 if a.quick else a.nulls) + 1):
        cases.append(([], 100 + seed))
    os.makedirs(a.out, exist_ok=True)
    runs, truth_runs = config_number(a.config, "runs"), config_number(a.config, "population_runs")
    evidence = config_number(a.config, "evidence_bic")
    first_truth_seed = int(config_number(a.config, "population_seed"))
    machine_file, machine = reduced_machine(a.config)
    print("reduced machine: %s (%s); settings %s; %d cases"
          % ("%s (%d per setting for the tool, %d others merged for each truth, from %d sets of runs); real windows "
             "6 x 30 s, simulated windows %g s" % (machine, runs, truth_runs, 1 if a.quick else a.truth_blocks,
                                                 config_number(a.config, "window_s")), machine_file, a.settings,
             len(cases)),
          flush=True)
    rows = []
    start = time.time()
    for truth, seed in cases:
        label = "+".join("%s=%g" % t for t in truth) or "null"
        d = os.path.join(a.out, "%s_seed%d" % (label, seed))
        os.makedirs(d, exist_ok=True)
        block = ((seed - 101) if not truth else (seed - 1)) % (1 if a.quick else a.truth_blocks)
        gen = [os.path.join(BIN, "vf_diagnose_generate"), "--config", a.config, "--out", d, "--seed", str(seed),
               "--settings", a.settings, "--set", "diagnose.generator.population_seed=%d"
               % (first_truth_seed + block * truth_runs)]
        for name, value in truth:
            gen += ["--truth", "%s=%g" % (name, value)]
        run(gen, os.path.join(d, "generate.log"))
        run([os.path.join(BIN, "vf_diagnose"), os.path.join(d, "recordings", "recordings.yaml"), "--config", a.config,
             "--out", os.path.join(d, "diagnosis"), "--seed", str(seed)], os.path.join(d, "diagnose.log"))
        report = json.load(open(os.path.join(d, "diagnosis", "report.json")))
        expected = "+".join(sorted(n for n, _ in truth)) or "baseline"
        best = "+".join(sorted(x.strip() for x in report["best"].split("+")))
        errors, pulls = [], []
        for name, value in truth:
            for cand in report["ranking"]:
                if cand["label"] == report["best"]:
                    for v in cand["values"]:
                        param = {"hertz": "force_exponent", "lubrication": "lubrication_speed", "media_wear": "wear_rate",
                                 "zero_offset": "zero_offset_n", "ringing": "ringing_damping",
                                 "fluid_abrasion": "fluid_removal", "sliding_work": "sliding_weight",
                                 "rolling_resistance": "rolling_friction", "fluid_drag": "fluid_level_m"}[name]
                        if v["name"] == param:
                            # hertz: the strength is the departure from the linear law, n - 1
                            ref = value - 1 if name == "hertz" else value
                            got = v["value"] - 1 if name == "hertz" else v["value"]
                            errors.append(abs(got - ref) / abs(ref))
                            # distance from the truth in its reported errors: the recordings' alone,
                            # and combined with the spread over the DEM runs (dem_error)
                            fit_err = v["error"]
                            both = math.hypot(fit_err, v.get("dem_error") or 0.0)
                            pulls.append((abs(v["value"] - value) / fit_err if fit_err > 0 else float("inf"),
                                          abs(v["value"] - value) / both if both > 0 else float("inf")))
        n_obs = len(report["observables"])
        truth_text = open(os.path.join(d, "truth.yaml")).read()
        concealed = "concealed: true" in truth_text
        needed = evidence + math.log(n_obs)  # to name one mechanism (BIC, k + 1)
        signal = float(truth_text.split("  signal_chi2:")[1].split("#")[0])
        # Through the tool's own uncertainty (truth files written before it was stated: unknown).
        tool_signal = (float(truth_text.split("tool_signal_chi2:")[1].split("#")[0])
                       if "tool_signal_chi2:" in truth_text else None)
        rows.append({"case": label, "seed": seed, "expected": expected, "best": best, "right": best == expected,
                     "param_error": max(errors) if errors else None,
                     "pull": [max(p[0] for p in pulls), max(p[1] for p in pulls)] if pulls else None,
                     "chi2_before": report["chi2_before"],
                     "chi2_after": report["chi2_after"], "n": n_obs, "concealed": concealed, "signal_chi2": signal,
                     "resolvable": signal >= needed,  # with a perfect simulation
                     "tool_signal_chi2": tool_signal,
                     "tool_resolvable": None if tool_signal is None else tool_signal >= needed})
        r = rows[-1]
        print("%-24s seed %3d  best %-26s %s  param err %s  chi2 %.1f -> %.1f (n %d)  signal %.0f (tool's view %s)%s%s%s  [%.0f s]"
              % (label, seed, best, "ok " if r["right"] else "MISS",
                 "%.0f %%" % (100 * r["param_error"]) if r["param_error"] is not None else "  - ",
                 r["chi2_before"], r["chi2_after"], n_obs, signal, "-" if tool_signal is None else "%.0f" % tool_signal,
                 "" if concealed else "  NOT CONCEALED",
                 "" if r["resolvable"] or not truth else "  BELOW RESOLUTION",
                 "  BELOW THE DEM STAGE'S RESOLUTION" if truth and r["resolvable"] and r["tool_resolvable"] is False else "",
                 time.time() - start), flush=True)
    json.dump(rows, open(os.path.join(a.out, "matrix.json"), "w"), indent=1)
    mech = [r for r in rows if r["expected"] != "baseline"]
    nulls = [r for r in rows if r["expected"] == "baseline"]
    right = sum(r["right"] for r in mech)
    within = [r for r in mech if r["right"] and r["param_error"] is not None]
    print("\nconcealed mechanism ranked first: %d of %d (%.0f %%; target >= 90 %%)"
          % (right, len(mech), 100.0 * right / max(1, len(mech))))
    resolvable = [r for r in mech if r["resolvable"]]
    print("  of the cases whose effect the recordings resolve at all (signal chi^2 >= %g + ln n, with a perfect "
          "simulation): %d of %d" % (evidence, sum(r["right"] for r in resolvable), len(resolvable)))
    seen = [r for r in mech if r["tool_resolvable"]]
    print("  of the cases whose effect may stand out of the tool's own uncertainty (signal chi^2 through it, with "
          "the simulation's variance of its DEM stage, an upper bound, >= %g + ln n): %d of %d"
          % (evidence, sum(r["right"] for r in seen), len(seen)))
    for name in STRENGTHS:
        sub = [r for r in mech if r["case"].startswith(name + "=")]
        print("  %-15s %d of %d" % (name, sum(r["right"] for r in sub), len(sub)))
    print("parameter within 25 %%: %d of %d correctly ranked (median error %.0f %%)"
          % (sum(r["param_error"] <= 0.25 for r in within), len(within),
             100 * sorted(r["param_error"] for r in within)[len(within) // 2] if within else float("nan")))
    pulled = [r for r in within if r["pull"] is not None]
    print("truth within 2 reported errors: %d of %d with the spread over the DEM runs, %d of %d with the "
          "recordings' error alone (median distance %.1f and %.1f errors)"
          % (sum(r["pull"][1] <= 2 for r in pulled), len(pulled), sum(r["pull"][0] <= 2 for r in pulled), len(pulled),
             sorted(r["pull"][1] for r in pulled)[len(pulled) // 2] if pulled else float("nan"),
             sorted(r["pull"][0] for r in pulled)[len(pulled) // 2] if pulled else float("nan")))
    print("fit (chi^2 / n): before %.2f, after %.2f (mechanism cases, medians); within the noise is ~1"
          % (sorted(r["chi2_before"] / r["n"] for r in mech)[len(mech) // 2] if mech else float("nan"),
             sorted(r["chi2_after"] / r["n"] for r in mech)[len(mech) // 2] if mech else float("nan")))
    print("false alarms on null cases: %d of %d (target <= 1 in 10)" % (sum(not r["right"] for r in nulls), len(nulls)))
    print("not concealable within the ordinary parameters' ranges: %d of %d mechanism cases"
          % (sum(not r["concealed"] for r in mech), len(mech)))
    print("wall time %.0f s" % (time.time() - start))


if __name__ == "__main__":
    main()
