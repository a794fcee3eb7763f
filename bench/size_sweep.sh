#!/usr/bin/env bash
# How the cost of a particle-step grows with the bed (the benchmark's target: "cost per
# particle-step flat from 1e4 to 1e6"), and what the spatial sort does for it
# (docs/performance.md#bed-size). dem_bench's bed at rest,
# full model, one thread pinned to one core, at each size twice:
#   sorted:   the engine as it runs (particles re-sorted along the Morton curve, or in slabs
#             on beds that fit in the caches, every 20 list builds);
#   unsorted: the same particles in a fixed random order of slots, never re-sorted
#             (dem_bench --order unsorted): the same physics and the same pairs, with the
#             data order the sort exists to avoid.
# Sizes and orders are interleaved within each repeat; the table takes medians over repeats.
#
#   bench/size_sweep.sh                      # sizes 1e4 2e4 5e4 1e5 2e5 5e5 1e6, 3 repeats
#   SIZES="10000 100000" REPS=2 CPU=0 STEPS=100 bench/size_sweep.sh
#   DEM_BENCH_BIN=build/tools/dem_bench ...  # use this binary (a Release build), build nothing
#   README= ...                              # leave README.md as it is (a trial run)
#
# Writes bench/results/<machine>/size_sweep.csv (every run) and size_sweep.md (the table,
# with the machine's cache sizes), puts the table in README.md between the size-sweep
# markers, and prints it. About 7 minutes on this machine.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${DEM_BENCH_BUILD:-$root/build-bench}"
sizes="${SIZES:-10000 20000 50000 100000 200000 500000 1000000}"
reps="${REPS:-3}"
cpu="${CPU:-0}"
# steps per timed run, the same at every size: the bed at rest loses contacts slowly over its
# first few hundred steps, so every size is timed over the same stretch of its history
steps="${STEPS:-100}"
model="$(lscpu | sed -n 's/^Model name: *//p' | head -1)"
machine="${DEM_BENCH_MACHINE:-$(echo "${model:-unknown}" | tr 'A-Z' 'a-z' | tr -cs 'a-z0-9' '-' | sed 's/-$//')-$(nproc)cpu}"
out="$root/bench/results/$machine"
readme="${README-$root/README.md}"
py=/usr/bin/python3
if [ -n "${DEM_BENCH_BIN:-}" ]; then
  bench="$DEM_BENCH_BIN"
else
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DDEM_NATIVE=ON -DDEM_BUILD_TESTS=OFF >/dev/null
  cmake --build "$build" -j2 --target dem_bench >/dev/null
  bench="$build/tools/dem_bench"
fi
for n in $sizes; do
  [ $(( n % 2500 )) -eq 0 ] || { echo "size_sweep: $n is not a multiple of 2500 (the rest bed's tile)" >&2; exit 2; }
done
mkdir -p "$out" "$build/bench-cache"
csv="$out/size_sweep.csv"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
commit="$(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)"
dirty="$(git -C "$root" status --porcelain -- engine tools 2>/dev/null | head -1)"
[ -n "$dirty" ] && commit="$commit+changes"
for r in $(seq "$reps"); do
  for n in $sizes; do
    for order in sorted unsorted; do
      taskset -c "$cpu" "$bench" speed --bed rest --n "$n" --variants full --threads 1 --reps 1 \
        --steps "$steps" --warmup 5 --order "$order" --cache "$build/bench-cache" \
        --csv "$tmp/run.csv" 2>"$tmp/log.txt" || { cat "$tmp/log.txt" >&2; exit 1; }
      echo "size_sweep: repeat $r, $n particles, $order: $(tail -1 "$tmp/log.txt" | sed 's/  */ /g')" >&2
    done
  done
done
$py - "$tmp/run.csv" "$csv" "$out/size_sweep.md" "$commit" "$cpu" "$reps" "$steps" "$readme" <<'EOF'
import csv, statistics as st, subprocess, sys, datetime
runs, csv_out, md_out, commit, cpu, reps, steps, readme = sys.argv[1:9]
rows = list(csv.DictReader(open(runs)))
with open(csv_out, "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
    w.writeheader()
    w.writerows(rows)
def cache(name):
    # getconf's sizes (a VM may report the socket's whole L3, not one core complex's)
    v = subprocess.run(["getconf", name], capture_output=True,
                       text=True).stdout.strip()
    if not v.isdigit() or int(v) == 0:
        return "?"
    b = int(v)
    return "%d MB" % (b >> 20) if b >= 1 << 20 else "%d kB" % (b >> 10)
sizes = sorted({int(r["n"]) for r in rows})
def med(n, bed, key):
    return st.median(float(r[key]) for r in rows if int(r["n"]) == n and r["bed"] == bed)
ns = {(n, b): med(n, b, "ns_per_particle_step") for n in sizes for b in ("rest", "rest-unsorted")}
cpp = {(n, b): med(n, b, "contacts_per_particle") for n in sizes for b in ("rest", "rest-unsorted")}
base = sizes[0]
lines = []
lines.append("Cost per particle-step against the bed's size (`bench/size_sweep.sh`; commit %s, %s; "
             "dem_bench's bed at rest, full model, 1 thread pinned to cpu%s, medians of %s "
             "interleaved repeats of %s steps). Caches as getconf reports them (a VM may report its socket's whole L3, not its core complex's): L1d %s, L2 %s, L3 %s. The bed takes about "
             "500 B per particle (the memory table), so 1e4 particles are 5 MB and 1e6 are 500 MB. Contacts per particle count each contact at both of its particles; ns per contact is the step's time over its contacts."
             % (commit, datetime.datetime.utcnow().strftime("%Y-%m-%dT%H:%MZ"), cpu, reps, steps,
                cache("LEVEL1_DCACHE_SIZE"), cache("LEVEL2_CACHE_SIZE"),
                cache("LEVEL3_CACHE_SIZE")))
lines.append("")
lines.append("| particles | ns per particle-step | vs %d | contacts per particle | ns per contact | vs %d | unsorted: ns per particle-step | unsorted vs sorted |" % (base, base))
lines.append("|---:|---:|---:|---:|---:|---:|---:|---:|")
for n in sizes:
    s, u = ns[(n, "rest")], ns[(n, "rest-unsorted")]
    c = cpp[(n, "rest")]
    # contacts per particle counts each contact at both its particles: a contact's cost is
    # the step's cost over N * c / 2 contacts
    pc = s / (c / 2.0)
    pcb = ns[(base, "rest")] / (cpp[(base, "rest")] / 2.0)
    lines.append("| %s | %.1f | %.2fx | %.2f | %.1f | %.2fx | %.1f | %.2fx |"
                 % (format(n, ","), s, s / ns[(base, "rest")], c, pc, pc / pcb, u, u / s))
text = "\n".join(lines) + "\n"
open(md_out, "w").write(text)
begin, end = "<!-- size-sweep:begin -->", "<!-- size-sweep:end -->"
doc = open(readme).read() if readme else ""
if begin in doc and end in doc:
    head, rest = doc.split(begin, 1)
    doc = head + begin + "\n" + text + rest[rest.index(end):]
    open(readme, "w").write(doc)
print(text)
EOF
