#!/usr/bin/env bash
# Usage: tools/install_deps.sh [PACKAGE...]
# Installs every build dependency from Debian's packages on a fresh machine (Debian 12), with
# apt-get, as root or through sudo. Idempotent: packages already present are skipped. Extra
# package names given as arguments are installed too (tools/install_fuzz_deps.sh uses that).
set -euo pipefail
. "$(dirname "$0")/cli_help.sh" "$@"
for p in "$@"; do
  case "$p" in -*) dem_usage_error "unknown option '$p'" ;; esac
done
pkgs=(build-essential cmake libeigen3-dev libyaml-cpp-dev catch2 libassimp-dev libfcl-dev
      libbullet-dev libomp-dev libopenmpi-dev openmpi-bin python3 python3-matplotlib
      python3-numpy pybind11-dev python3-dev python3-pytest "$@")
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all packages present"
  exit 0
fi
echo "install_deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
