#!/usr/bin/env bash
# Installs the Debian 12 packages hilbert_explorer needs, skipping those already present.
# Idempotent: a second run installs nothing and does not touch the network.
#   scripts/install_deps.sh          core library, apps, tests, benchmarks
#   scripts/install_deps.sh --ros    also the ROS 1 packages for ros/ (hilbert_explorer_ros)
#   scripts/install_deps.sh --fuzz   also clang + libFuzzer for test/fuzz (scripts/fuzz.sh, test.sh)
#   scripts/install_deps.sh --screenshot   also rviz and a virtual X server (scripts/rviz_screenshot.sh)
set -euo pipefail
core=(build-essential cmake ninja-build ccache pkg-config
      libeigen3-dev liboctomap-dev libfcl-dev libyaml-cpp-dev
      libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev
      libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev nlohmann-json3-dev python3)
ros=(catkin libroscpp-dev libtf2-ros-dev libvisualization-msgs-dev libnav-msgs-dev
     libsensor-msgs-dev libgeometry-msgs-dev librostest-dev python3-roslaunch python3-rostest
     python3-rostopic rosout libstd-srvs-dev libros-rosgraph-msgs-dev python3-std-msgs
     # the Python message classes of the topics the nodes use: without them `rostopic echo
     # /cmd_vel` (or /map, /scan, the markers) fails with "Cannot load message class"
     python3-geometry-msgs python3-nav-msgs python3-sensor-msgs python3-visualization-msgs)
# clang-14 compiles the fuzzers, libclang-rt-14-dev holds libFuzzer and the sanitizer runtimes,
# llvm-14 the llvm-symbolizer that puts file:line into sanitizer reports.
fuzz=(clang-14 libclang-rt-14-dev llvm-14)
# rviz under Xvfb for scripts/rviz_screenshot.sh (not needed to build or test the package).
screenshot=(rviz xvfb libgl1-mesa-dri imagemagick x11-utils)
want=("${core[@]}")
for arg in "$@"; do
  case "$arg" in
    --ros) want+=("${ros[@]}") ;;
    --fuzz) want+=("${fuzz[@]}") ;;
    --screenshot) want+=("${screenshot[@]}") ;;
    -h|--help) sed -n '2,8p' "$0"; exit 0 ;;
    *) echo "install_deps.sh: unknown option '$arg' (use --ros, --fuzz, --screenshot or --help)" >&2; exit 2 ;;
  esac
done
missing=()
for p in "${want[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  echo "install_deps: all ${#want[@]} packages present"
  exit 0
fi
echo "install_deps: installing ${#missing[@]} package(s): ${missing[*]}"
sudo=""
if [[ $(id -u) -ne 0 ]]; then sudo="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
