#!/usr/bin/env python3
"""Regenerates the performance table from the committed benchmark CSVs.

Reads bench/results/<machine>/{speed,memory,phases}.csv and machine.txt (written by
bench/run_core_bench.sh) and the LIGGGHTS comparison's page, docs/liggghts.md (written by
bench/liggghts/run_compare.sh), renders one markdown block per machine and writes it
  - to docs/perf_table.md (always), and
  - between the markers <!-- perf-table:begin --> and <!-- perf-table:end --> in README.md,
    when README.md has them (nothing else in README.md is touched).
Nothing is rerun: the table is regenerated from those stored files alone.
Standard library only. Usage: bench/update_readme.py [--check]  (--check: exit 1 if stale)
"""
import csv
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RESULTS = os.path.join(ROOT, "bench", "results")
BEGIN, END = "<!-- perf-table:begin -->", "<!-- perf-table:end -->"
LIGGGHTS_DOC = os.path.join(ROOT, "docs", "liggghts.md")
NOT_SIDE_BY_SIDE = "\u2014"  # the "vs LIGGGHTS" cell of a row LIGGGHTS did not run side by side


def read_csv(path):
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def liggghts_rest():
    """The bed at rest as bench/liggghts/run_compare.sh timed it, ours and LIGGGHTS side by side
    on one core. Its raw outputs stay in out/liggghts/ (not committed); what is stored is the
    page it writes through bench/liggghts/report.py, docs/liggghts.md, whose machine line and
    "Bed at rest, N particles" table are read here. Returns a dict (cpu, date, commit, n, ours,
    liggghts, ratio: the page's median of the per-repeat ratios at 1 worker) or None."""
    if not os.path.exists(LIGGGHTS_DOC):
        return None
    text = open(LIGGGHTS_DOC).read()
    m = re.search(r"^Machine: ([^;]*); ([^;]*); .*; ([^;]*); load average at start", text, re.M)
    sec = re.search(r"^### Bed at rest, ([\d,]+) particles", text, re.M)
    if not m or not sec:
        return None
    row = re.search(r"^\| 1 \| ([0-9.e+-]+) \| ([0-9.e+-]+) \| ([0-9.]+)x \|",
                    text[sec.end():].split("\n## ", 1)[0], re.M)
    if not row:
        return None
    return {"cpu": m.group(1).strip(), "date": m.group(2).strip(), "commit": m.group(3).strip(),
            "n": int(sec.group(1).replace(",", "")), "ours": float(row.group(1)),
            "liggghts": float(row.group(2)), "ratio": row.group(3)}


def built_clean(lig):
    """Whether the comparison ran on a committed build (no uncommitted changes recorded)."""
    return bool(lig) and "uncommitted" not in lig["commit"] and "dirty" not in lig["commit"]


def sci(v):
    m, e = f"{float(v):.2e}".split("e")
    return f"{m}e{int(e)}"


def machine_block(name, lig):
    d = os.path.join(RESULTS, name)
    speed = read_csv(os.path.join(d, "speed.csv"))
    memory = read_csv(os.path.join(d, "memory.csv"))
    phases = read_csv(os.path.join(d, "phases.csv"))
    info = {}
    if os.path.exists(os.path.join(d, "machine.txt")):
        for line in open(os.path.join(d, "machine.txt")):
            k, _, v = line.partition(":")
            info[k.strip()] = v.strip()
    if not speed:
        return ""
    out = [f"#### {name}", ""]
    out.append(f"{info.get('cpu', '?')}; {info.get('compiler', '?')}; "
               f"{info.get('flags', '?')}; commit {info.get('commit', '?')}, "
               f"{info.get('date', '?')}; load average {info.get('load average at start', '?')}"
               " at start (a shared machine: absolute rates are noisy, ratios are measured "
               "within one run)." +
               (f" A cache line from one CPU to the other: {info['core to core at start']} at "
                f"start, {info.get('core to core at end', '?')} at end "
                "(bench/diagnostics/core_to_core.c: about 220 ns between two core complexes, "
                "50-80 within one, 35-47 between one core's two hyperthreads; where the host "
                "puts the two vCPUs bounds the 2-thread column)."
                if 'core to core at start' in info else ""))
    out.append("")

    def row(bed, n, variant, threads):
        for r in speed:
            if (r["bed"], r["n"], r["variant"], r["threads"]) == (bed, str(n), variant, str(threads)):
                return r
        return None

    # throughput, full model
    out.append("Full model (gravity, walls, friction, rolling resistance, rotation); "
               "particle-steps per second, best of interleaved repeats (noise on the shared "
               "machine only adds time; medians are in speed.csv).")
    out.append("")
    out.append("| bed | particles | 1 thread | 2 threads | 2 vs 1 thread | ns per particle-step "
               "(1 thread) | pairs per particle (half list) | contacts per particle | "
               "rebuilds per 1000 steps | vs LIGGGHTS 1 core |")
    out.append("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    keys = sorted({(r["bed"], int(r["n"])) for r in speed}, key=lambda k: (k[0] != "rest", k[1]))
    # the only ratio to LIGGGHTS shown is the one measured side by side, on the bed and machine
    # LIGGGHTS ran (the comparison's own run, not this table's rate); every other row gets none
    lig_row = (("rest", lig["n"]) if built_clean(lig) and lig["cpu"] == info.get("cpu") else None)
    for bed, n in keys:
        r1, r2 = row(bed, n, "full", 1), row(bed, n, "full", 2)
        if not r1:
            continue
        label = bed + (" (LIGGGHTS case)" if bed == "rest" and n == 15000 else "")
        out.append(
            f"| {label} | {n:,} | {sci(r1['best_particle_steps_per_s'])} | "
            f"{sci(r2['best_particle_steps_per_s']) if r2 else '-'} | "
            f"{r2['best_speedup_vs_1_thread'] + 'x' if r2 else '-'} | "
            f"{1e9 / float(r1['best_particle_steps_per_s']):.0f} | "
            f"{float(r1['pairs_per_particle']):.2f} | "
            f"{float(r1['contacts_per_particle']):.2f} | {float(r1['rebuilds_per_1000_steps']):.1f} | "
            f"{lig['ratio'] + 'x' if (bed, n) == lig_row else NOT_SIDE_BY_SIDE} |")
    out.append("")

    # optional effects
    variants = ["norolling", "norotation", "nofriction"]
    rest_ns = sorted({int(r["n"]) for r in speed if r["bed"] == "rest"})
    if rest_ns:
        out.append("Cost of the optional effects (beds at rest): speed relative to the full "
                   "model (best repeats), 1 thread / 2 threads; contacts per particle in "
                   "brackets. Each variant drops one more effect: no rolling resistance; then "
                   "no rotation; then no friction (normal contact only: the bed, packed with "
                   "friction, starts to collapse, so it has fewer contacts to compute).")
        out.append("")
        out.append("| particles | full (contacts) | " +
                   " | ".join(f"without {v[2:]}" for v in variants) + " |")
        out.append("|---:|---:|" + "---:|" * len(variants))
        for n in rest_ns:
            f1 = row("rest", n, "full", 1)
            cells = [f"1 ({float(f1['contacts_per_particle']):.2f})" if f1 else "-"]
            for v in variants:
                a, b = row("rest", n, v, 1), row("rest", n, v, 2)
                cells.append(f"{a['best_speed_vs_full'] if a else '-'} / "
                             f"{b['best_speed_vs_full'] if b else '-'} "
                             f"({float(a['contacts_per_particle']):.2f})" if a else "-")
            out.append(f"| {n:,} | " + " | ".join(cells) + " |")
        out.append("")

    # memory
    if memory:
        out.append("Memory, bytes per particle (from vector capacities after the run; peak RSS "
                   "from VmHWM, one World per process, minus the RSS before the bed was built). "
                   "The cell grid is held only while the list is rebuilt: it is not in the "
                   "totals (the peak RSS has it). The contact history is the springs of the "
                   "particle pairs and of the wall contacts.")
        out.append("")
        out.append("| particles | particle state | neighbour list | pair buffer | contact history "
                   "| walls + other | total | total without history | cell grid (rebuild) "
                   "| peak RSS |")
        out.append("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
        for r in sorted(memory, key=lambda r: int(r["n"])):
            rest = float(r["walls_B"]) + float(r["other_B"])
            out.append(f"| {int(r['n']):,} | {float(r['state_B']):.0f} | "
                       f"{float(r['neighbor_list_B']):.0f} | {float(r['pair_buffer_B']):.0f} | "
                       f"{float(r['history_B']):.0f} | {rest:.0f} | {float(r['total_B']):.0f} | "
                       f"{float(r['total_without_history_B']):.0f} | "
                       f"{float(r['rebuild_grid_B']):.0f} | "
                       f"{float(r['peak_rss_B_per_particle']):.0f} |")
        out.append("")

    # phases
    if phases:
        for n in sorted({int(r["n"]) for r in phases}):
            out.append(f"Where the time goes, bed at rest, {n:,} particles, full model "
                       "(each phase timed on its own; ns per particle per call; share of a "
                       "whole step in brackets; a rebuild happens every 1/rate steps; "
                       "rebuild_in_run is what a run pays per rebuild: the rebuild and the two "
                       "evaluations after it, which make the new list's plans, less two ordinary "
                       "evaluations).")
            out.append("")
            names = [r["phase"] for r in phases if int(r["n"]) == n and r["threads"] == "1"]
            out.append("| threads | " + " | ".join(names) + " |")
            out.append("|---:|" + "---:|" * len(names))
            for t in sorted({r["threads"] for r in phases if int(r["n"]) == n}):
                cells = []
                for p in names:
                    r = next(r for r in phases
                             if int(r["n"]) == n and r["threads"] == t and r["phase"] == p)
                    cells.append(f"{float(r['ns_per_particle']):.0f} "
                                 f"({100 * float(r['fraction_of_step']):.0f}%)")
                out.append(f"| {t} | " + " | ".join(cells) + " |")
            out.append("")
    return "\n".join(out)


def render():
    machines = sorted(m for m in os.listdir(RESULTS)
                      if os.path.isdir(os.path.join(RESULTS, m))) if os.path.isdir(RESULTS) else []
    lig = liggghts_rest()
    blocks = [b for b in (machine_block(m, lig) for m in machines) if b]
    head = ("Core benchmark (`bench/run_core_bench.sh`; method and profile in "
            "[docs/performance.md](docs/performance.md)). ")
    if built_clean(lig):
        head += (f"vs LIGGGHTS 1 core: ours over LIGGGHTS 3.8, one core each, measured side by "
                 f"side by `bench/liggghts/run_compare.sh` on the {lig['n']:,}-particle bed at "
                 f"rest ([docs/liggghts.md](docs/liggghts.md): {lig['cpu']}, commit "
                 f"{lig['commit'].split()[0]}, {lig['date']}; LIGGGHTS "
                 f"{sci(lig['liggghts'])}, ours {sci(lig['ours'])} particle-steps/s there), "
                 "not against this table's own "
                 f"rates; {NOT_SIDE_BY_SIDE} where LIGGGHTS did not run the same bed side by side "
                 "(every other row, the settling beds included).")
    elif lig:
        head += (f"vs LIGGGHTS 1 core: {NOT_SIDE_BY_SIDE} in every row: the stored comparison "
                 f"([docs/liggghts.md](docs/liggghts.md), {lig['date']}) ran on a build with "
                 f"uncommitted changes (at {lig['commit'].split()[0]}); rerun "
                 "`bench/liggghts/run_compare.sh` on a committed build.")
    else:
        head += (f"vs LIGGGHTS 1 core: {NOT_SIDE_BY_SIDE} in every row: no side-by-side LIGGGHTS "
                 "run is stored (`bench/liggghts/run_compare.sh` writes docs/liggghts.md).")
    body = "\n\n".join(blocks) if blocks else "No results yet: run bench/run_core_bench.sh."
    return f"{BEGIN}\n{head}\n\n{body}\n{END}\n"


def write_atomic(path, text):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def main():
    check = "--check" in sys.argv[1:]
    block = render()
    stale = False
    table = os.path.join(ROOT, "docs", "perf_table.md")
    doc = block.replace("](docs/", "](")  # links relative to docs/
    if not os.path.exists(table) or open(table).read() != doc:
        stale = True
        if not check:
            os.makedirs(os.path.dirname(table), exist_ok=True)
            write_atomic(table, doc)
    readme = os.path.join(ROOT, "README.md")
    if os.path.exists(readme):
        text = open(readme).read()
        i, j = text.find(BEGIN), text.find(END)
        if i >= 0 and j > i:
            new = text[:i] + block.rstrip("\n") + text[j + len(END):]
            if new != text:
                stale = True
                if not check:
                    write_atomic(readme, new)
        else:
            print(f"README.md has no {BEGIN} ... {END} block; wrote docs/perf_table.md only",
                  file=sys.stderr)
    if check and stale:
        print("performance table is stale: run bench/update_readme.py", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
