#!/usr/bin/env bash
# Installs the Debian 12 packages that building, testing, the demo and the benchmarks need.
# Idempotent: only missing packages are installed, and apt is not touched when none are.
# On ROS Noetic (ROS_DISTRO=noetic or /opt/ros/noetic, Ubuntu 20.04) Debian's ROS package
# names would clash with the ros-noetic-* packages, so rosdep installs what package.xml
# declares instead; training's Python packages are in docs/training.md.
set -euo pipefail

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  SUDO="sudo"
fi

if [ "${ROS_DISTRO:-}" = "noetic" ] || [ -d /opt/ros/noetic ]; then
  root=$(cd "$(dirname "$0")/.." && pwd)
  if ! command -v rosdep >/dev/null; then
    echo "install_deps: ROS Noetic found but no rosdep: $SUDO apt-get install python3-rosdep" >&2
    exit 1
  fi
  if [ ! -d /etc/ros/rosdep/sources.list.d ]; then
    $SUDO rosdep init
  fi
  [ -d "${ROS_HOME:-$HOME/.ros}/rosdep" ] || rosdep update
  echo "install_deps: ROS Noetic: rosdep install --from-paths $root --ignore-src -y"
  rosdep install --from-paths "$root" --ignore-src -y --rosdistro noetic
  exit 0
fi

PACKAGES=(
  # build tools and the ROS 1 build system
  build-essential cmake catkin python3-catkin-pkg
  # ROS 1 (Debian's own packages)
  ros-core-dev libnodelet-dev libnodeletlib-dev libnodeletlib-tools python3-nodelet
  libmessage-filters-dev libimage-transport-dev image-transport-tools libcv-bridge-dev
  libtf2-ros-dev libtf2-eigen-dev libtf2-sensor-msgs-dev
  libvisualization-msgs-dev librosbag-dev
  python3-rosbag python3-rostest python3-roslaunch python3-rosmaster rviz
  # message modules for the Python rostest nodes and the demo summary
  python3-sensor-msgs python3-std-srvs python3-geometry-msgs python3-visualization-msgs
  python3-diagnostic-msgs python3-tf2-msgs
  # rosrun (docs: rosrun stairnet_ros stairnet_node)
  rosbash
  python3-dynamic-reconfigure libdynamic-reconfigure-config-init-mutex-dev
  libdiagnostic-updater-dev
  # the core library
  libopencv-dev libpcl-dev libeigen3-dev
  # tests and benchmarks (pcl_conversions: the cloud layout test)
  libpcl-conversions-dev libgtest-dev libgmock-dev googletest libbenchmark-dev
  # training, export and evaluation
  python3-torch python3-onnx python3-opencv python3-numpy python3-tqdm python3-matplotlib
  python3-pytest python3-yaml
  # headless RViz screenshots
  xvfb x11-apps imagemagick
)

missing=()
for package in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#PACKAGES[@]} system packages are present"
  exit 0
fi

echo "install_deps: installing ${#missing[@]} missing packages: ${missing[*]}"
$SUDO apt-get update
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
