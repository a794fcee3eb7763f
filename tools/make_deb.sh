#!/usr/bin/env bash
# Usage: tools/make_deb.sh [BUILD_DIR]
# Builds the Debian package dem_<version>_<arch>.deb: configures BUILD_DIR (default build-deb/
# in the checkout) as a Release build for the install prefix /usr with DEM_NATIVE=OFF (no
# -march=native: a package runs on other CPUs) and without the tests, builds the library and
# programs (not the Python module, which a python3-dem package would carry: docs/python.md),
# and packs them with cpack -G DEB (cmake/DemPackaging.cmake) into BUILD_DIR. The
# .deb's path is the last line printed. Install it with apt-get install ./dem_*.deb. Needs
# the build dependencies (tools/install_deps.sh) and dpkg-shlibdeps (Debian's dpkg-dev).
set -euo pipefail
. "$(dirname "$0")/cli_help.sh" "$@"
case "${1:-}" in -*) dem_usage_error "unknown option '$1'" ;; esac
[ $# -le 1 ] || dem_usage_error "unexpected argument '$2' (one BUILD_DIR at most)"
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build-deb}"
me="$(basename "$0")"
for tool in cmake cpack dpkg-shlibdeps dpkg; do
  command -v "$tool" > /dev/null || {
    echo "$me: $tool not found: install the Debian package $([ "$tool" = dpkg-shlibdeps ] && echo dpkg-dev || echo "$tool")" >&2
    exit 1
  }
done
mkdir -p "$build"
build="$(cd "$build" && pwd)"
log="$build/make_deb.log"
step() {  # a step's output goes to the log, shown when it fails
  "$@" >> "$log" 2>&1 || { tail -40 "$log" >&2; echo "$me: failed: $* (log: $log)" >&2; exit 1; }
}
: > "$log"
step cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX=/usr \
  -DDEM_NATIVE=OFF -DDEM_BUILD_TESTS=OFF -DDEM_BUILD_TOOLS=ON -DDEM_BUILD_PYTHON=OFF
step cmake --build "$build" -j"$(nproc)"
rm -f "$build"/dem_*.deb
step cpack -G DEB --config "$build/CPackConfig.cmake" -B "$build"
debs=("$build"/dem_*.deb)
[ ${#debs[@]} -eq 1 ] && [ -f "${debs[0]}" ] || {
  echo "$me: cpack wrote no single dem_*.deb in $build (log: $log)" >&2
  exit 1
}
echo "${debs[0]}"
