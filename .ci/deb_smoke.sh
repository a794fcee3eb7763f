#!/usr/bin/env bash
# Usage: .ci/deb_smoke.sh
# The Debian package, built and installed as a user would (as root, or through sudo):
#  1. tools/make_deb.sh builds dem_<version>_<arch>.deb in a scratch folder;
#  2. apt-get install ./dem_*.deb (with its Recommends, python3-matplotlib);
#  3. from an empty folder: dem_plate_drag --version; the installed small scene
#     (/usr/share/dem/configs/plate_drag_small.yaml) with a shorter bed preparation and a
#     30 mm drag instead of 90 (a copy beside the run, its mesh named in /usr/share/dem/meshes),
#     which must write summary.json, drag.csv and the plots and be placed on the installed
#     accuracy studies; the installed programs must carry no AVX code (no -march=native);
#  4. a host project (.ci/deb_host) built with find_package(dem) against the package alone
#     steps a World with a tool and the Bullet coupling, and every Debian package that owns a
#     file the installed CMake config uses (the configs its find_dependency calls load, the
#     paths its targets name) must be in the .deb's Depends;
#  5. apt-get remove dem, which must leave no /usr/share/dem behind.
# Refuses to run where a dem package is installed already. Leaves nothing in the checkout;
# prints each step's duration.
set -euo pipefail
cd "$(dirname "$0")/.."
root="$PWD"
me="deb_smoke"
fail() {
  echo "$me: $1" >&2
  exit 1
}
[ $# -eq 0 ] || { echo "$me: unexpected argument '$1' (usage: .ci/deb_smoke.sh)" >&2; exit 2; }
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
if dpkg-query -W -f='${Status}' dem 2> /dev/null | grep -q "install ok installed"; then
  fail "a dem package is installed already; this test installs and removes its own (apt-get remove dem first)"
fi
checkout_before="$(git status --porcelain --ignored 2> /dev/null || true)"
work="$(mktemp -d)"
installed=0
cleanup() {
  [ "$installed" -eq 1 ] && $SUDO apt-get remove -y dem > "$work/remove.log" 2>&1
  rm -rf "$work"
}
trap cleanup EXIT
export DEBIAN_FRONTEND=noninteractive
t0=$(date +%s)
t=$t0
lap() {
  local now
  now=$(date +%s)
  echo "$me: $1 $(( now - t )) s"
  t=$now
}

# 1. the package
deb="$(tools/make_deb.sh "$work/build" | tail -1)"
[[ "$deb" == */dem_*.deb ]] || fail "tools/make_deb.sh printed '$deb', expected the path of a dem_*.deb"
depends="$(dpkg-deb -f "$deb" Depends)"
echo "$me: built $(basename "$deb"); Depends: $depends"
lap "build the .deb"

# 2. installed as the README says
(cd "$(dirname "$deb")" && $SUDO apt-get install -y --install-recommends "./$(basename "$deb")") \
  > "$work/install.log" 2>&1 || { tail -20 "$work/install.log"; fail "apt-get install of $deb failed"; }
installed=1
dpkg-query -W -f='${Status}' python3-matplotlib 2> /dev/null | grep -q "install ok installed" \
  || fail "python3-matplotlib (the package's Recommends) was not installed with it"
lap "apt-get install"

# 3. the installed programs, from an empty folder
run="$work/run"
mkdir -p "$run/empty"
cd "$run/empty"
version="$(dem_plate_drag --version)" || fail "dem_plate_drag --version failed"
[[ "$version" == "dem_plate_drag (dem $(dpkg-deb -f "$deb" Version)) "* ]] \
  || fail "dem_plate_drag --version printed '$version', expected the package's version"
echo "$me: $version"
progs="$(dpkg -L dem | grep '^/usr/bin/.')" || fail "the package installed no programs in /usr/bin"
for prog in $progs; do
  objdump -d "$prog" > "$work/prog.asm" || fail "objdump -d $prog failed (binutils installed?)"
  n=$(grep -c '%[yz]mm' "$work/prog.asm" || true)
  [ "$n" -eq 0 ] || fail "$prog has $n instructions on AVX registers: it was built for this CPU (DEM_NATIVE=ON)"
done
small=/usr/share/dem/configs/plate_drag_small.yaml
scene="$run/plate_drag_small_short.yaml"
sed 's#\.\./meshes/#/usr/share/dem/meshes/#' "$small" > "$scene"
grep -q '/usr/share/dem/meshes/' "$scene" || fail "$small names no mesh as ../meshes/..."
shorten() {  # KEY VALUE: the scene's one "KEY:" line gets VALUE
  local n
  n=$(grep -c "^ *$1:" "$scene" || true)
  [ "$n" -eq 1 ] || fail "expected one '$1:' line in $small, found $n"
  sed -i "s|^\( *$1:\).*|\1 $2|" "$scene"
}
shorten settle_time 0.15
shorten max_relax_time 0.1
shorten distance_mm 30
shorten steady_window_mm "[20, 30]"
shorten yield_distance_mm 10
shorten phi_f_ranges_mm "[[0, 10], [10, 20], [20, 30]]"
dem_plate_drag "$scene" --out "$run/out" > "$run/drag.log" 2>&1 \
  || { tail -20 "$run/drag.log"; fail "the installed dem_plate_drag failed on $scene"; }
for f in summary.json drag.csv drag.png surface.png; do
  [ -s "$run/out/$f" ] || { tail -20 "$run/drag.log"; fail "the installed dem_plate_drag wrote no $f"; }
done
python3 -c '
import json, math, sys
s = json.load(open(sys.argv[1]))
f = s.get("mean_drag_N")
sys.exit(0 if isinstance(f, float) and math.isfinite(f) and f > 0 else 1)' "$run/out/summary.json" \
  || fail "summary.json has no positive mean_drag_N"
grep -Eq "accuracy +study /usr/share/dem/docs/accuracy_data/" "$run/drag.log" \
  || fail "the installed dem_plate_drag did not place the scene on the installed accuracy studies"
[ -z "$(ls -A "$run/empty")" ] || fail "the installed dem_plate_drag wrote into its working folder: $(ls -A "$run/empty")"
cd "$root"
echo "$me: $(grep -E '^phi_0' "$run/drag.log")"
lap "installed plate drag (short)"

# 4. a host project against the package alone
host="$work/host"
cmake -S .ci/deb_host -B "$host" -DCMAKE_BUILD_TYPE=Release > "$work/host.log" 2>&1 \
  && cmake --build "$host" >> "$work/host.log" 2>&1 \
  || { tail -30 "$work/host.log"; fail "the host project did not build against the installed package"; }
"$host/deb_host" "$small" || fail "the host program built against the installed package failed"
config="$(dpkg -L dem | grep '/cmake/dem/demConfig.cmake$')" || fail "the package has no demConfig.cmake"
files=()
for name in $(sed -n 's/^ *find_dependency(\([A-Za-z0-9_-]*\).*/\1/p' "$config"); do
  dir="$(sed -n "s|^$name""_DIR:PATH=||p" "$host/CMakeCache.txt")"
  # none: found in module mode by CMake's own finder (OpenMP, which comes with the compiler)
  [ -n "$dir" ] || continue
  cfg="$(ls "$dir"/*[Cc]onfig.cmake 2> /dev/null | head -1)"
  [ -n "$cfg" ] || fail "no CMake config of $name in $dir"
  files+=("$cfg")
done
for f in $(grep -ho '"[^"]*"' "$(dirname "$config")"/demTargets*.cmake | tr -d '"' | tr ';' '\n' \
           | grep '^/.' | sort -u); do
  files+=("$f")
done
[ ${#files[@]} -gt 0 ] || fail "found no file that the installed CMake config uses"
deps=" $(echo "$depends" | tr ',|' '\n\n' | sed 's/(.*//; s/ //g' | tr '\n' ' ') "
for f in "${files[@]}"; do
  owners="$(dpkg -S "$f" 2> /dev/null | sed 's/: .*//' | tr ',' '\n' | sed 's/:.*//; s/ //g')" \
    || fail "no Debian package owns $f, which the installed CMake config uses"
  echo "$owners" | grep -qx dem && continue
  ok=0
  for o in $owners; do [[ "$deps" == *" $o "* ]] && ok=1; done
  [ "$ok" -eq 1 ] || fail "$f, which the installed CMake config uses, belongs to $owners, not in Depends: $depends"
done
echo "$me: find_package(dem) works; Depends covers the packages of the ${#files[@]} files its config uses"
lap "host project"

# 5. removed cleanly
$SUDO apt-get remove -y dem > "$work/remove.log" 2>&1 || { tail -20 "$work/remove.log"; fail "apt-get remove dem failed"; }
installed=0
[ ! -e /usr/share/dem ] || fail "apt-get remove dem left /usr/share/dem: $(find /usr/share/dem | head -5)"
[ "$(git status --porcelain --ignored 2> /dev/null || true)" = "$checkout_before" ] \
  || fail "the test left files in the checkout: $(git status --porcelain --ignored)"
lap "apt-get remove"
echo "$me: passed in $(( $(date +%s) - t0 )) s"
