#!/usr/bin/env bash
# Seconds of computation per simulated second and peak resident memory for 30 kg of each media
# type at 140 min^-1 (issues 3 and 6), on the threads OpenMP is given (default: all cores).
# Each media type first needs its settled 30 kg fill: poured and saved under results/fills on
# the first run (long: minutes for the spheres, half an hour to more than an hour for each clump type on 2 cores), reused
# afterwards. --mass KG runs a smaller fill of every media type (same bowl, disc and protocol),
# for the cost of a clump body against a sphere body when the 30 kg clump fills are not poured.
# --seconds S runs S simulated seconds from the disc's start, all of them in the figure (default
# 0.3: 0.1 of spin-up and 0.2 after it; the study's workload is --seconds 15, 35 minutes for
# RS 11 G on 2 cores).
#   bench/bench_media.sh [--mass KG] [--seconds S] [MEDIA ...]      e.g. bench/bench_media.sh "RS 11 G"
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
mass=30.0
seconds=0.3
while [ $# -gt 0 ]; do
  case "$1" in
    --mass) mass=${2:?"--mass needs a value (kg)"}; shift 2 ;;
    --seconds) seconds=${2:?"--seconds needs a value (s)"}; shift 2 ;;
    *) break ;;
  esac
done
[[ $seconds =~ ^[0-9]+([.][0-9]+)?$ ]] && duration=$(awk -v s="$seconds" 'BEGIN {if (s <= 0.1) exit 1; print s - 0.1}') ||
  { echo "bench_media.sh: --seconds needs a number above 0.1 (the spin-up), got '$seconds'" >&2; exit 2; }
./scripts/build.sh vf_run > /dev/null
media=("$@")
[ ${#media[@]} -gt 0 ] || media=("RS 11 G" "RS 07/15 ZS" "RS 10/15 S")
out=results/bench_media
summaries=()
mkdir -p "$out"
for m in "${media[@]}"; do
  slug=$(echo "$m" | tr -c 'A-Za-z0-9\n' '_')
  [ "$mass" = "30.0" ] || slug="${slug}_${mass}kg"
  [ "$seconds" = "0.3" ] || slug="${slug}_${seconds}s"
  cfg="$out/$slug.yaml"
  /usr/bin/python3 scripts/machine_config.py "$cfg" media="$m" media_mass="$mass" disc_speed_rpm=140 \
    spin_up_time=0.1 duration="$duration" profile_window=0.1 'workpieces=[]'
  ./build/devel/lib/virtual_finishing/vf_run "$cfg" --out "$out/$slug" --no-bag > "$out/$slug.log"
  printf '%-12s %s kg, %s spheres, %s bodies: %s s of computation per simulated second over %s s, peak memory %s MB\n' "$m" "$mass" \
    "$(awk '$1 == "spheres" {print $2}' "$out/$slug/summary.txt")" \
    "$(awk '$1 == "media_bodies" {print $2}' "$out/$slug/summary.txt")" \
    "$(awk '$1 == "compute_seconds_per_simulated_second" {print $2}' "$out/$slug/summary.txt")" "$seconds" \
    "$(awk '$1 == "peak_resident_memory_MB" {print $2}' "$out/$slug/summary.txt")"
  awk -v m="$m" '$1 == "fill_compute_seconds" {c = $2} $1 == "pour_simulated_seconds" {p = $2}
    END {if (c != "") printf "%-12s fill poured (%.2f s simulated) and settled in %.0f s of computation\n", m, p, c}' \
    "$out/$slug/summary.txt"
  summaries+=("$m|$out/$slug/summary.txt")
done
# Issue 6: a clump body should cost no more than 1.5 times its sub-sphere count times a sphere
# body (both figures from this run, the same mass and machine).
sphere_cost=""
for entry in "${summaries[@]}"; do
  file=${entry#*|}
  read -r spheres bodies cost < <(awk '$1 == "spheres" {s = $2} $1 == "media_bodies" {b = $2}
    $1 == "compute_seconds_per_simulated_second" {c = $2} END {print s, b, c}' "$file")
  if [ "$spheres" = "$bodies" ] && [ -z "$sphere_cost" ]; then sphere_cost=$(awk -v c="$cost" -v b="$bodies" 'BEGIN {print c / b}'); fi
  if [ -n "$sphere_cost" ] && [ "$spheres" != "$bodies" ]; then
    awk -v m="${entry%%|*}" -v c="$cost" -v b="$bodies" -v s="$spheres" -v one="$sphere_cost" 'BEGIN {
      per = (c / b) / one; n = s / b
      printf "%-12s a body costs %.2f sphere bodies; %g sub-spheres: %.2f times a sphere body per sub-sphere (target <= 1.5)\n", m, per, n, per / n }'
  fi
done
