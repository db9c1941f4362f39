#!/usr/bin/env bash
# Seconds of computation per simulated second and peak resident memory for 30 kg of each media
# type at 140 min^-1 (issues 3 and 6), on the threads OpenMP is given (default: all cores).
# Each media type first needs its settled 30 kg fill: poured and saved under results/fills on
# the first run (long: minutes for the spheres, hours for the clumps on 2 cores), reused
# afterwards.
#   bench/bench_media.sh [MEDIA ...]      e.g. bench/bench_media.sh "RS 11 G"
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
./scripts/build.sh vf_run > /dev/null
media=("$@")
[ ${#media[@]} -gt 0 ] || media=("RS 11 G" "RS 07/15 ZS" "RS 10/15 S")
out=results/bench_media
mkdir -p "$out"
for m in "${media[@]}"; do
  slug=$(echo "$m" | tr -c 'A-Za-z0-9\n' '_')
  cfg="$out/$slug.yaml"
  /usr/bin/python3 scripts/machine_config.py "$cfg" media="$m" media_mass=30.0 disc_speed_rpm=140 \
    spin_up_time=0.1 duration=0.2 profile_window=0.1 'workpieces=[]'
  ./build/devel/lib/virtual_finishing/vf_run "$cfg" --out "$out/$slug" --no-bag > "$out/$slug.log"
  printf '%-12s %s spheres, %s bodies: %s s of computation per simulated second, peak memory %s MB\n' "$m" \
    "$(awk '$1 == "spheres" {print $2}' "$out/$slug/summary.txt")" \
    "$(awk '$1 == "media_bodies" {print $2}' "$out/$slug/summary.txt")" \
    "$(awk '$1 == "compute_seconds_per_simulated_second" {print $2}' "$out/$slug/summary.txt")" \
    "$(awk '$1 == "peak_resident_memory_MB" {print $2}' "$out/$slug/summary.txt")"
done
