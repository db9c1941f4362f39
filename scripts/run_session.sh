#!/usr/bin/env bash
# The README's first command: set up, build, and run a short force-measurement session through
# roslaunch (the emulated wireless sensor in 2 kg of RS 11 G at 140 min^-1, f_k = 0.01, two measurements of
# 0.5 s), which records its bag; then plot it and say where the bag, the sensor summary and the
# plots are. Arguments are passed to roslaunch (e.g. speed:=160 media:="RS 10/15 S").
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
./scripts/setup.sh
./scripts/build.sh dem_simulator force_sensor roughness_predictor session_markers vf_run vf_predict_bag
set +u
source build/devel/setup.bash
set -u
out="$root/results/sessions/force_measurement-$(date +%Y%m%d-%H%M%S)"
# f_k = 0.01 instead of the study's 0.001, for a short first run: sqrt(10) fewer steps, and in this
# second of 2 kg the contact body meets some 30 media (2 at f_k = 0.001, which runs as well: the
# walls hold out a medium the sensor presses near or past its size into the soft polyurethane).
roslaunch virtual_finishing force_measurement.launch media_mass:=2 f_k:=0.01 measurement_duration:=0.5 \
  repetitions:=2 spin_up:=0.3 "sensor_position:=[0.1, 0.0, 0.09]" out:="$out" "$@"
if [ ! -f "$out/summary.txt" ] || grep -Eq '^stopped_(on_request|unstable) +1$' "$out/summary.txt"; then
  echo "error: the simulation did not finish (see the dem_simulator lines above); what was recorded is in $out" >&2
  exit 1
fi
bag=$(ls "$out"/force_measurement_*.bag)
plots=$(/usr/bin/python3 scripts/plot_session.py "$bag" --out "$out" || true)
cat <<TXT

Force measurement session done (simulated: 2 kg of media, f_k = 0.01, sensor dropped at 0.3 s, 2 x 0.5 s measured).
  bag:            $bag
                  (rosbag info it; replay in rviz: roslaunch virtual_finishing replay.launch bag:=$bag)
  sensor summary: $out/sensor_summary.csv  (mean contact force and contact frequency per measurement)
  sensor log:     $out/sensor.log          (the SD-card format of docs/sensor_log_format.md)
  plots:          $plots
  DEM results:    $out/summary.txt, flow_profile.csv, workpiece_path.csv, region_contacts.csv
TXT
