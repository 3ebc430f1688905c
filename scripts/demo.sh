#!/usr/bin/env bash
# `make demo`: replays the generated demo bag through the StairNet nodelet (replay.launch, RViz
# on a virtual display), prints a summary and writes annotated frames and an RViz screenshot
# into demo_output/.
#   scripts/demo.sh [WS]      environment: DEMO_RATE (playback speed, default 1),
#                             DEMO_MODEL (ONNX model, default models/stairnet_v3_demo.onnx),
#                             DEMO_BAG (a bag of one's own instead of the generated one),
#                             DEMO_OUT (output folder, default demo_output),
#                             DEMO_SUMMARY_ARGS (more arguments of demo_summary.py),
#                             DEMO_DEFAULTS (0: no second nodelet with the shipped parameters)
set -euo pipefail
ws=${1:-build/ws}
root=$(cd "$(dirname "$0")/.." && pwd)
ws=$(cd "$ws" && pwd)
demo_dir="$root/build/demo"
out_dir=${DEMO_OUT:-$root/demo_output}
bag=${DEMO_BAG:-$demo_dir/stairs.bag}
summary_args=(--sequence "$demo_dir/sequence")
if [ -n "${DEMO_BAG:-}" ]; then
  read -r -a summary_args <<<"${DEMO_SUMMARY_ARGS:-}"
fi
rate=${DEMO_RATE:-1.0}
model=${DEMO_MODEL:-$root/models/stairnet_v3_demo.onnx}
export PATH="/usr/bin:/bin:/usr/sbin:/sbin:$PATH"  # Debian's python3 for the ROS tools
set +u
# shellcheck disable=SC1091
source "$ws/devel/setup.bash"
set -u

mkdir -p "$demo_dir" "$out_dir"
if [ -n "${DEMO_BAG:-}" ] && [ ! -f "$bag" ]; then
  echo "demo: DEMO_BAG=$bag does not exist" >&2
  exit 1
elif [ ! -f "$bag" ]; then
  echo "demo: generating the demo sequence and bag in $demo_dir"
  "$ws/devel/lib/stairnet_ros/stairnet_synth" sequence --out "$demo_dir/sequence" --frames 150 \
    --rate 15 --seed 1 --direction ascending
  /usr/bin/python3 "$root/scripts/synth_to_bag.py" "$demo_dir/sequence" "$bag.part"
  mv "$bag.part" "$bag"
fi
if [ ! -f "$model" ]; then
  echo "demo: the demo model $model is missing; falling back to test/data/tiny_stairnet.onnx" \
       "(random weights: it finds no stairs)" >&2
  model="$root/test/data/tiny_stairnet.onnx"
fi

# A roscore and an X display of our own, so that nothing else on the machine is disturbed.
free_port() {
  /usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("", 0)); print(s.getsockname()[1])'
}
port=$(free_port)
export ROS_MASTER_URI="http://localhost:$port"
display_number=$((90 + RANDOM % 500))
while [ -e "/tmp/.X11-unix/X$display_number" ] || [ -e "/tmp/.X$display_number-lock" ]; do
  display_number=$((display_number + 1))
done
export DISPLAY=":$display_number"
export LIBGL_ALWAYS_SOFTWARE=1

pids=()
cleanup() {
  # Newest first, each gone before the next: the launch (RViz, nodelet, roscore), then the X
  # server (RViz aborts when its display vanishes under it).
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do
    local pid=${pids[$i]}
    kill -INT "$pid" 2>/dev/null || continue
    for _ in $(seq 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
    kill -KILL "$pid" 2>/dev/null || true
  done
}
trap cleanup EXIT

Xvfb "$DISPLAY" -screen 0 1600x900x24 -nolisten tcp >"$demo_dir/xvfb.log" 2>&1 &
pids+=($!)
rm -f "$out_dir"/frame_*.png "$out_dir"/rviz.png "$out_dir"/summary.txt
# The shipped parameters, but clouds from every 4th depth pixel in both directions (RViz renders
# with software OpenGL under Xvfb and stalls on full-resolution clouds), filtered to the stair's
# surfaces (cheap at that stride).
config="$demo_dir/stairnet_demo.yaml"
sed -e 's/^cloud_stride: *[0-9]*/cloud_stride: 4/' -e 's/^enable_cloud_filter: *[a-z]*/enable_cloud_filter: true/' \
  "$root/config/stairnet.yaml" >"$config"
for setting in 'cloud_stride: 4' 'enable_cloud_filter: true'; do
  grep -q "^$setting" "$config" || { echo "demo: '$setting' not set in $config" >&2; exit 1; }
done
echo "demo: settings   shipped config/stairnet.yaml   this demo (RViz)"
echo "demo:            cloud_stride 1                 cloud_stride 4"
echo "demo:            enable_cloud_filter false      enable_cloud_filter true"
echo "demo: replaying $bag (rate $rate) with model $model"
roslaunch -p "$port" stairnet_ros replay.launch bag:="$bag" rate:="$rate" paused:=true \
  gui:=true model_path:="$model" config:="$config" >"$demo_dir/roslaunch.log" 2>&1 &
pids+=($!)
# The same bag through a second nodelet with the shipped parameters, in the same manager: the
# summary shows its stair model next to the demo's, so the demo's settings hide nothing.
if [ "${DEMO_DEFAULTS:-1}" != "0" ]; then
  wait_for_node() {
    for _ in $(seq 120); do rosnode list 2>/dev/null | grep -qx "$1" && return 0; sleep 0.5; done
    echo "demo: node $1 did not start" >&2
    return 1
  }
  wait_for_node /stairnet_manager
  roslaunch -p "$port" stairnet_ros stairnet.launch name:=stairnet_defaults \
    manager:=/stairnet_manager model_path:="$model" >"$demo_dir/roslaunch_defaults.log" 2>&1 &
  pids+=($!)
  wait_for_node /stairnet_defaults
fi

if ! /usr/bin/python3 "$root/scripts/demo_summary.py" --out "$out_dir" --display "$DISPLAY" \
     --bag "$bag" "${summary_args[@]}"; then
  echo "demo: FAILED; the launch log is $demo_dir/roslaunch.log" >&2
  tail -n 30 "$demo_dir/roslaunch.log" >&2
  exit 1
fi
echo "demo: outputs in $out_dir (launch log: $demo_dir/roslaunch.log)"
