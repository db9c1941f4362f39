#!/usr/bin/env bash
# The README's first command: set up, build, and run the default experiment (media spheres
# dropped into the bowl with the disc turning), then say where the results are.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
./scripts/setup.sh
./scripts/build.sh vf_run
out="results/bowl_fill-$(date +%Y%m%d-%H%M%S)"
./build/devel/lib/virtual_finishing/vf_run config/experiments/bowl_fill.yaml --out "$out"
/usr/bin/python3 scripts/plot_bowl_fill.py "$out" > /dev/null
cat <<TXT

What this shows: 300 ceramic spheres (10 mm, RS 11 G) fall into the 400 mm bowl while the disc
turns at 140 min^-1; the disc throws them outwards against the wall and drags them round.
  $out/bed.png          picture: speeds and bed height over time, final bed from above and the side
  $out/timeseries.csv   energy, mean and tangential speed, bed height, contacts over time
  $out/final_state.csv  position and velocity of every sphere at the end
  $out/experiment.bag   /media/poses (geometry_msgs/PoseArray) and /clock; try: rosbag info $out/experiment.bag
TXT
