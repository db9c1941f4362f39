#!/usr/bin/env bash
# render_replay.sh: replays a recorded session bag in rviz without a screen and saves one screenshot.
#
#   usage: scripts/render_replay.sh BAG [OUT.png]        (OUT default: docs/session.png)
#
# What it does:
#   1. starts a virtual X server (Xvfb :99, 1280x800x24; the next free display if :99 is taken)
#      unless DISPLAY already names a working one;
#   2. runs `roslaunch virtual_finishing replay.launch bag:=BAG rate:=R` (rosbag play --clock,
#      the session_markers node and rviz with config/session.rviz) on a private ROS master on a
#      free port, started by roslaunch, so a running session or test is not disturbed.
#      R slows the playback so the bag lasts about RENDER_PLAY_S wall seconds: rviz on the software
#      renderer takes seconds to start and draws a 17,000-body media list at about 7 frames/s;
#   3. waits until the bag clock has reached RENDER_AT of the bag and media markers were published,
#      then until rviz has drawn a few frames (successive grabs of the 3D view differ), saves the last
#      grab (xwd -root | convert) as OUT.png;
#   4. stops roslaunch (SIGINT: rviz, player, marker node and the master it started) and the X
#      server it started. On failure it keeps the logs and prints where they are.
#
# Environment (optional): RENDER_VIEW="FRAME DISTANCE [YAW PITCH]" starts rviz from a copy of
# config/session.rviz whose orbit camera looks at the origin of FRAME (e.g. "workpiece_0 0.15 3.14
# 0.6" for a close-up of the dRa map; replay.launch then runs with rviz:=false, this script starts
# rviz),
# RENDER_PLAY_S (40), RENDER_AT (0.75, fraction of the bag's length),
# RENDER_TIMEOUT (RENDER_PLAY_S + 120 s of wall time), RENDER_FRAMES (3 changed grabs, 1 s apart),
# RENDER_KEEP (set: keep the logs and grabs).
# Needs the package on ROS_PACKAGE_PATH (source devel/setup.bash), xvfb, x11-apps (xwd),
# x11-utils (xdpyinfo) and imagemagick (/usr/bin/convert, compare).
set -euo pipefail

usage() { echo "usage: $0 BAG [OUT.png]   (default OUT: docs/session.png)" >&2; exit 2; }
die() { echo "render_replay: $*" >&2; exit 1; }

[[ $# -ge 1 && $# -le 2 ]] || usage
here="$(cd "$(dirname "$0")/.." && pwd)"
bag="$(realpath -e "$1" 2>/dev/null)" || die "$1: no such bag"
out="$(realpath -m "${2:-$here/docs/session.png}")"
play_s="${RENDER_PLAY_S:-40}"
render_at="${RENDER_AT:-0.75}"
frames="${RENDER_FRAMES:-3}"
convert=/usr/bin/convert

for tool in roslaunch rosbag rospack xwd xdpyinfo "$convert" /usr/bin/compare /usr/bin/python3; do
  command -v "$tool" >/dev/null || die "$tool not found"
done
rospack find virtual_finishing >/dev/null 2>&1 ||
  die "package virtual_finishing not found: source devel/setup.bash of a build first"
mkdir -p "$(dirname "$out")"
start="$(rosbag info -y -k start "$bag" 2>/dev/null)" || die "$bag: not a readable bag (rosbag info fails)"
length="$(rosbag info -y -k duration "$bag")"
read -r rate target timeout_s < <(/usr/bin/python3 -c "
d, s, p, a = float('$length'), float('$start'), float('$play_s'), float('$render_at')
print('%.4f %.6f %.0f' % (min(1.0, max(1e-3, d / p)), s + a * d, float('${RENDER_TIMEOUT:-0}') or p + 120))" 2>/dev/null) ||
  die "RENDER_PLAY_S, RENDER_AT and RENDER_TIMEOUT must be numbers"

work="$(mktemp -d /tmp/render_replay.XXXXXX)"
xvfb_pid="" launch_pid="" rviz_pid="" waiter_pid="" ok=0

stop() {  # SIGINT, then SIGTERM after 15 s
  [[ -n "$1" ]] && kill -0 "$1" 2>/dev/null || return 0
  kill -INT "$1" 2>/dev/null || true
  for _ in $(seq 1 30); do kill -0 "$1" 2>/dev/null || break; sleep 0.5; done
  kill -0 "$1" 2>/dev/null && kill -TERM "$1" 2>/dev/null || true
  wait "$1" 2>/dev/null || true
}

cleanup() {
  if [[ -n "$waiter_pid" ]]; then kill -TERM "$waiter_pid" 2>/dev/null || true; wait "$waiter_pid" 2>/dev/null || true; fi
  stop "$rviz_pid"
  stop "$launch_pid"
  if [[ -n "$xvfb_pid" ]]; then
    kill -TERM "$xvfb_pid" 2>/dev/null || true
    wait "$xvfb_pid" 2>/dev/null || true
  fi
  rm -f "$work"/view*.png
  if [[ $ok == 1 && -z "${RENDER_KEEP:-}" ]]; then rm -rf "$work"; else echo "render_replay: logs kept in $work" >&2; fi
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# --- 1. display ---------------------------------------------------------------------------
if [[ -z "${DISPLAY:-}" ]] || ! xdpyinfo >/dev/null 2>&1; then
  n=99
  while [[ -e /tmp/.X$n-lock || -e /tmp/.X11-unix/X$n ]]; do n=$((n + 1)); done
  Xvfb ":$n" -screen 0 1280x800x24 -nolisten tcp >"$work/xvfb.log" 2>&1 &
  xvfb_pid=$!
  export DISPLAY=":$n"
  for _ in $(seq 1 50); do xdpyinfo >/dev/null 2>&1 && break; sleep 0.2; done
  xdpyinfo >/dev/null 2>&1 || die "Xvfb on $DISPLAY did not start (see $work/xvfb.log)"
fi

# --- 2. private master and the replay -----------------------------------------------------
port=11400
while (exec 3<>"/dev/tcp/127.0.0.1/$port") 2>/dev/null; do port=$((port + 1)); done
export ROS_MASTER_URI="http://127.0.0.1:$port" ROS_LOG_DIR="$work/log"
unset ROS_IP
export ROS_HOSTNAME=localhost

echo "render_replay: $bag: ${length} s, played at rate $rate; capture after t = $target s on $DISPLAY"

if [[ -z "${RENDER_VIEW:-}" ]]; then
  roslaunch virtual_finishing replay.launch bag:="$bag" rate:="$rate" >"$work/launch.log" 2>&1 &
  launch_pid=$!
else
  read -r frame distance yaw pitch <<<"$RENDER_VIEW"
  [[ -n "$distance" ]] || die "RENDER_VIEW=\"$RENDER_VIEW\": want FRAME DISTANCE [YAW PITCH]"
  sed -e "s|^      Target Frame: .*|      Target Frame: $frame|" -e "s|^      Distance: .*|      Distance: $distance|" \
    -e "s|^        Z: .*|        Z: 0|" \
    ${yaw:+-e "s|^      Yaw: .*|      Yaw: $yaw|"} ${pitch:+-e "s|^      Pitch: .*|      Pitch: $pitch|"} \
    "$(rospack find virtual_finishing)/config/session.rviz" >"$work/session.rviz"
  roslaunch virtual_finishing replay.launch bag:="$bag" rate:="$rate" rviz:=false >"$work/launch.log" 2>&1 &
  launch_pid=$!
  for _ in $(seq 1 60); do rosparam get /use_sim_time >/dev/null 2>&1 && break; sleep 0.5; done
  rviz -d "$work/session.rviz" >"$work/rviz.log" 2>&1 &
  rviz_pid=$!
fi

# --- 3. wait for the bag time and the media, then for rviz to draw -------------------------
# (in the background: `wait` lets a signal to this script through at once)
/usr/bin/python3 - "$target" "$timeout_s" "$launch_pid" <<'EOF' &
import os, sys, time
import rosgraph, rospy
from rosgraph_msgs.msg import Clock
from visualization_msgs.msg import MarkerArray

target, timeout, launch = float(sys.argv[1]), float(sys.argv[2]), int(sys.argv[3])
state = {"t": -1.0, "media": 0}
deadline = time.time() + timeout
while not rosgraph.Master("/render_replay").is_online():  # roslaunch starts the master
    if time.time() > deadline: sys.exit(1)
    time.sleep(0.5)
rospy.init_node("render_replay_wait", anonymous=True, disable_signals=True)
def on_clock(m): state["t"] = m.clock.to_sec()
def on_markers(m):
    if any(k.ns == "media" and k.points for k in m.markers): state["media"] += 1
rospy.Subscriber("/clock", Clock, on_clock, queue_size=1)
rospy.Subscriber("/markers", MarkerArray, on_markers, queue_size=2)
while time.time() < deadline:
    try: os.kill(launch, 0)
    except OSError: print("render_replay: roslaunch ended (bag over?)", file=sys.stderr); sys.exit(1)
    if state["t"] >= target and state["media"] >= 2: sys.exit(0)
    time.sleep(0.2)
print("render_replay: timeout at t = %.3f, media marker arrays %d" % (state["t"], state["media"]), file=sys.stderr)
sys.exit(1)
EOF
waiter_pid=$!
wait "$waiter_pid" || die "gave up waiting for t = $target s and media markers (see $work/launch.log)"

# A grab of the screen, and of the middle of rviz's 3D view (right of the Displays panel, above the
# Time panel): only there do moving media change the picture (the Time panel changes anyway).
grab() {
  xwd -root -silent | "$convert" xwd:- "$work/grab$1.png"
  "$convert" "$work/grab$1.png" -gravity center -crop 50%x50%+100+0 +repage "$work/view$1.png"
}
alive() { kill -0 "$launch_pid" 2>/dev/null && { [[ -z "$rviz_pid" ]] || kill -0 "$rviz_pid" 2>/dev/null; }; }
changed=0 i=0
grab 0
while [[ $changed -lt $frames ]]; do
  alive || die "the replay ended before rviz drew $frames frames (see $work/launch.log)"
  [[ $i -lt $((frames * 10)) ]] || die "the 3D view did not change: rviz is not drawing (see $work/launch.log)"
  sleep 1
  i=$((i + 1))
  grab "$i"
  /usr/bin/compare -metric AE "$work/view$((i - 1)).png" "$work/view$i.png" null: 2>/dev/null || changed=$((changed + 1))
done
alive || die "the replay ended during the capture (see $work/launch.log)"
[[ "$("$convert" "$work/view$i.png" -format '%[fx:standard_deviation > 0.02]' info:)" == 1 ]] ||
  die "the 3D view is blank (see $work/launch.log)"
cp "$work/grab$i.png" "$out"
ok=1
echo "render_replay: wrote $out"
