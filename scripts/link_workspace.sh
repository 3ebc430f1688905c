#!/usr/bin/env bash
# Puts the package into the catkin workspace: WS/src/stairnet_ros/<entry> -> <repo>/<entry> for
# every top-level entry of the repository except build/.
#
# Why not one symlink WS/src/stairnet_ros -> <repo>: the workspace lives in <repo>/build, so that
# link would contain itself, and roslib's resource search (roslaunch PKG FILE, <node pkg= type=>,
# rostest) follows symlinks: it walks the repository ~40 times and finds every launch file 40
# times ("multiple files named [stairnet.launch]"). Run on every `make build`, so new top-level
# entries appear and deleted ones disappear.
set -euo pipefail
ws=${1:-build/ws}
root=$(cd "$(dirname "$0")/.." && pwd)
pkg="$ws/src/stairnet_ros"

mkdir -p "$ws/src"
if [ -L "$pkg" ]; then
  rm "$pkg"  # the old single link (rm on the link itself, never its target)
fi
mkdir -p "$pkg"
pkg_abs=$(cd "$pkg" && pwd)

for entry in "$root"/*; do
  name=$(basename "$entry")
  if [ "$name" = build ]; then
    continue
  fi
  target=$(realpath --relative-to="$pkg_abs" "$entry")
  if [ "$(readlink "$pkg/$name" 2>/dev/null || true)" != "$target" ]; then
    ln -sfn "$target" "$pkg/$name"
  fi
done
# Links whose entry was removed from the repository.
for link in "$pkg"/*; do
  if [ -L "$link" ] && [ ! -e "$link" ]; then
    rm "$link"
  fi
done
