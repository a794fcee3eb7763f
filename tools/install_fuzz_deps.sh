#!/usr/bin/env bash
# Optional extras for .ci/fuzz.sh and the ThreadSanitizer part of .ci/sanitize.sh (Debian 12):
# clang 14 with its runtime libraries (libFuzzer, the sanitizers) and LLVM's OpenMP runtime,
# whose Archer tool makes OpenMP visible to ThreadSanitizer. The main build needs none of it.
set -euo pipefail
pkgs=(clang libclang-rt-14-dev libomp-dev)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_fuzz_deps: all packages present"
  exit 0
fi
echo "install_fuzz_deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
