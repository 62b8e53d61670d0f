# Sourced by the scripts: configure + build one build folder.
#   he_build DIR [cmake args...]
HE_ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
he_build() {
  local dir=$1; shift
  cmake -S "$HE_ROOT" -B "$dir" -G Ninja "$@" >/dev/null
  cmake --build "$dir" -j "$(nproc)"
}
