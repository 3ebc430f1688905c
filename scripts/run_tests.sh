#!/usr/bin/env bash
# Runs every test: core gtests and rostests through catkin, then the Python tests with pytest.
set -uo pipefail
ws=${1:-build/ws}
jobs=${2:-2}
root=$(cd "$(dirname "$0")/.." && pwd)
# The catkin environment scripts read unset variables: source them without -u.
set +u
# shellcheck disable=SC1091
source "$ws/devel/setup.bash"
set -u

failed=0
rm -rf "$ws/build/test_results"
catkin_make -C "$ws" -j"$jobs" tests || failed=1
if [ $failed -eq 0 ]; then
  catkin_make -C "$ws" -j1 run_tests || true
  catkin_test_results --verbose "$ws/build/test_results" || failed=1
fi

(cd "$root" && /usr/bin/python3 -m pytest -q -p no:cacheprovider test/python) || failed=1

if [ $failed -ne 0 ]; then
  echo "make test: FAILED"
  exit 1
fi
echo "make test: all test suites passed"
