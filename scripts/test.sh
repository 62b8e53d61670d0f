#!/usr/bin/env bash
# Installs what is missing, then builds and runs every test:
#   1. Release build (build/), warnings as errors, all unit tests via ctest (tests needing the
#      shared data set ../shared/data fail if it is absent: HE_REQUIRE_SHARED_DATA=ON);
#   2. the same unit tests under AddressSanitizer + UndefinedBehaviorSanitizer (build-asan/);
#   3. install to a prefix and build test/consumer against it with find_package(hilbert_explorer);
#   4. the fuzz targets (clang, libFuzzer + ASan + UBSan, build-fuzz/): every seed corpus once, then
#      HE_FUZZ_BOUNDED_SECONDS (10) of fuzzing per target, one fuzzer at a time;
#   5. the ROS 1 package ros/ (hilbert_explorer_ros): its Debian packages (install_deps.sh --ros),
#      a catkin build against the prefix of stage 3 (build/ros_ws), its unit tests and rostests.
set -euo pipefail
source "$(dirname "$0")/common.sh"
"$HE_ROOT/scripts/install_deps.sh" --fuzz
jobs=$(nproc)

echo "== [1/5] Release build + tests"
# CI has ../shared/data: tests that need it fail instead of skipping if it is missing.
he_build "$HE_ROOT/build" -DCMAKE_BUILD_TYPE=Release -DHE_WERROR=ON -DHE_REQUIRE_SHARED_DATA=ON -DHE_BUILD_TESTS=ON \
  -DHE_BUILD_BENCHMARKS=ON -DHE_BUILD_APPS=ON
ctest --test-dir "$HE_ROOT/build" --output-on-failure -j "$jobs"

echo "== [2/5] ASan + UBSan build + tests"
he_build "$HE_ROOT/build-asan" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHE_SANITIZE=ON -DHE_WERROR=ON \
  -DHE_REQUIRE_SHARED_DATA=ON -DHE_BUILD_BENCHMARKS=OFF -DHE_BUILD_APPS=OFF
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir "$HE_ROOT/build-asan" --output-on-failure -j "$jobs"

echo "== [3/5] install + find_package consumer"
prefix="$HE_ROOT/build/install-prefix"
rm -rf "$prefix" "$HE_ROOT/build/consumer"
cmake --install "$HE_ROOT/build" --prefix "$prefix" >/dev/null
cmake -S "$HE_ROOT/test/consumer" -B "$HE_ROOT/build/consumer" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
cmake --build "$HE_ROOT/build/consumer"
"$HE_ROOT/build/consumer/consumer"

echo "== [4/5] fuzz targets: seed corpora, then ${HE_FUZZ_BOUNDED_SECONDS:-10} s of fuzzing each"
he_fuzz_build -DHE_FUZZ_BOUNDED_SECONDS="${HE_FUZZ_BOUNDED_SECONDS:-10}"
ctest --test-dir "$HE_ROOT/build-fuzz" --output-on-failure -L fuzz-corpus  # one fuzzer process at a time
ctest --test-dir "$HE_ROOT/build-fuzz" --output-on-failure -L fuzz-bounded

echo "== [5/5] ROS package: build against the installed core + unit tests and rostests"
ros_t0=$SECONDS
"$HE_ROOT/scripts/install_deps.sh" --ros
he_ros_build -DHE_WERROR=ON -DCATKIN_ENABLE_TESTING=ON all tests >/dev/null
# rostopic (a ROS user's first debugging tool) loads the Python class of every message it shows.
/usr/bin/python3 -c "import geometry_msgs.msg, nav_msgs.msg, sensor_msgs.msg, visualization_msgs.msg" ||
  { echo "test.sh: the Python message packages of the nodes' topics are missing" >&2; exit 1; }
# rostest starts its own master on a free port; its logs go to a throw-away ROS_HOME.
ros_home=$(mktemp -d)
ROS_HOME="$ros_home" ctest --test-dir "$HE_ROS_WS/build" --output-on-failure
rm -rf "$ros_home"
echo "ROS stage: $((SECONDS - ros_t0)) s"
echo "test.sh: all stages passed"
