#!/usr/bin/python3
"""Writes docs/liggghts.md (and docs/figures/liggghts_drag.png) from the outputs of
bench/liggghts/run_compare.sh in OUT (default out/liggghts). Usage: report.py OUT DOC"""
import glob
import json
import os
import re
import statistics
import sys

import numpy as np

out = sys.argv[1] if len(sys.argv) > 1 else 'out/liggghts'
doc = sys.argv[2] if len(sys.argv) > 2 else 'docs/liggghts.md'
fig_rel = 'figures/liggghts_drag.png'
fig = os.path.join(os.path.dirname(doc), fig_rel)
meta = dict(l.split(': ', 1) for l in open(os.path.join(out, 'machine.txt')).read().splitlines() if ': ' in l)
V = json.load(open(os.path.join(out, 'lig_full', 'vars.json')))


def scene_windows(yaml):
    t = open(yaml).read()
    sw = [float(x) * 1e-3 for x in re.search(r'steady_window_mm: \[([^\]]*)\]', t).group(1).split(',')]
    y = float(re.search(r'yield_distance_mm: (\S+)', t).group(1)) * 1e-3
    return sw[0], sw[1], y


S0, S1, YX = scene_windows('configs/liggghts_small.yaml')


def summarize(X, F):
    """engine/analysis/drag_series.cpp summarizeDrag, for both codes' series alike."""
    m = (X >= S0) & (X <= S1)
    mean = float(F[m].mean())
    sig = float(F[m].std(ddof=1))
    fmax, f10 = -1e300, 0.0
    for k in range(len(X)):
        if X[k] > YX:
            if k > 0:
                t = (YX - X[k - 1]) / (X[k] - X[k - 1])
                f10 = F[k - 1] + t * (F[k] - F[k - 1])
                fmax = max(fmax, f10)
            break
        fmax = max(fmax, F[k])
        f10 = F[k]
    return dict(mean=mean, sigma=sig, sigma_over_mean=sig / mean, fmax=fmax, f10=f10,
                ratio=fmax / f10, n=int(m.sum()))


def ours_series(d):
    a = np.loadtxt(os.path.join(d, 'drag.csv'), delimiter=',', skiprows=1)
    return a[:, 1], a[:, 2]


def lig_series(d):
    a = np.loadtxt(os.path.join(d, 'drag_raw.txt'), comments='#')
    return a[:, 2], a[:, 3]


def lig_speed(d):
    """particle-steps/s over all runs of the log (sum of atoms x steps / sum of loop time)."""
    ps, t, procs = 0.0, 0.0, 0
    for m in re.finditer(r'Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms',
                         open(os.path.join(d, 'log.liggghts')).read()):
        t += float(m.group(1))
        procs = int(m.group(2))
        ps += float(m.group(3)) * float(m.group(4))
    return ps / t if t > 0 else float('nan')


def ours_speed(d):
    return float(json.load(open(os.path.join(d, 'summary.json')))['particle_steps_per_s'])


def rest_ours(f):
    rows = open(f).read().splitlines()
    h = rows[0].split(',')
    r = dict(zip(h, rows[-1].split(',')))
    return float(r['particle_steps_per_s'])


def med(x):
    return statistics.median(x) if x else float('nan')


# ----------------------------------------------------------------- timings (interleaved)
def timing_table(prefix_ours, prefix_lig, ours_fn, lig_fn):
    rows = []
    for w in (1, 2):
        o, l = [], []
        for r in range(1, 100):
            do = os.path.join(out, '%s_w%d_r%d' % (prefix_ours, w, r))
            dl = os.path.join(out, '%s_w%d_r%d' % (prefix_lig, w, r))
            try:  # a repeat counts when both codes finished it
                a, b = ours_fn(do), lig_fn(dl)
            except (OSError, KeyError, ValueError, IndexError):
                continue
            if b == b:
                o.append(a)
                l.append(b)
        ratios = [a / b for a, b in zip(o, l)]
        rows.append((w, o, l, ratios))
    return rows


def fmt_list(x):
    return ', '.join('%.2e' % v for v in x)


drag_rows = timing_table('ours_timing', 'lig_timing', ours_speed, lig_speed)
rest_rows = timing_table('rest_ours', 'rest_lig', lambda d: rest_ours(os.path.join(d, 'speed.csv')),
                         lig_speed)

# ----------------------------------------------------------------- drag series
Xo, Fo = ours_series(os.path.join(out, 'ours_full'))
Xl, Fl = lig_series(os.path.join(out, 'lig_full'))
so, sl = summarize(Xo, Fo), summarize(Xl, Fl)
ours_sum = json.load(open(os.path.join(out, 'ours_full', 'summary.json')))
noise = []
for d in sorted(glob.glob(os.path.join(out, 'seed*', 'drag'))):
    if os.path.exists(os.path.join(d, 'summary.json')):
        noise.append((os.path.basename(os.path.dirname(d)), summarize(*ours_series(d))))
ext_noise = os.environ.get('LIG_NOISE_JSON')
seeds_all = [('seed1', so)] + noise


def spread(key):
    v = [s[key] for _, s in seeds_all]
    return (statistics.stdev(v), max(v) - min(v)) if len(v) > 1 else (float('nan'), float('nan'))


import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt
os.makedirs(os.path.dirname(fig), exist_ok=True)
plt.figure(figsize=(8, 4.2))
for name, _ in noise:
    x, f = ours_series(os.path.join(out, name, 'drag'))
    plt.plot(x * 1e3, f, color='0.75', lw=0.8, label='ours, other beds (%s)' % name)
plt.plot(Xo * 1e3, Fo, color='C0', lw=1.2, label='ours (dem_plate_drag)')
plt.plot(Xl * 1e3, Fl, color='C3', lw=1.2, label='LIGGGHTS 3.8')
plt.axvspan(S0 * 1e3, S1 * 1e3, color='C2', alpha=0.08, label='steady window')
plt.xlabel('X (mm)')
plt.ylabel('F_D (N)')
plt.title('Plate drag, same bed and plate in both codes (200 Hz means)')
plt.legend(fontsize=8, loc='upper left')
plt.tight_layout()
plt.savefig(fig, dpi=120)

# ----------------------------------------------------------------- the page
L = []
A = L.append
loaded = float(meta['load average at start'].split()[0]) > 0.5
A('# Our engine against LIGGGHTS 3.8: the same plate drag\n')
A('Generated by `bench/liggghts/run_compare.sh` (`bench/liggghts/report.py`) from one run; do not '
  'edit by hand. Method, inputs and the physics mapping: [bench/liggghts/README.md](../bench/liggghts/README.md) '
  'and the sections below.\n')
A('Machine: %s; %s; LIGGGHTS %s (Debian package `liggghts`, MPI only: no OpenMP styles in the build), %s; '
  'our build: %s; %s; load average at start %s.%s\n'
  % (meta.get('cpu', '?'), meta.get('date', '?'), meta.get('liggghts', '?'), meta.get('mpi', '?'),
     meta.get('build', '?'), meta.get('commit', '?'), meta['load average at start'],
     ' **The machine was shared and loaded while this ran (load average above 0.5 at start): absolute rates are '
     'noisy; the ratios come from interleaved runs, each pair of runs close in time.**' if loaded else ''))

A('A cache line from one vCPU to the other (`bench/diagnostics/core_to_core.c`): %s at the start, %s at '
  'the end. About 220 ns is a trip between two core complexes, 50-80 ns one within a shared L3, 35-47 ns '
  'between the two hyperthreads of one core, where two workers share one core\'s units: the host\'s '
  'placement of the two vCPUs bounds what 2 workers of either code can gain '
  '(docs/performance.md#noise).\n' % (meta.get('core to core at start', '?'), meta.get('core to core at end', '?')))
A('## Speed: particle-steps per second\n')
A('Every repeat runs our engine and LIGGGHTS back to back at 1 worker, both pinned to the same core (cpu0 in '
  'odd repeats, cpu1 in even ones: the two vCPUs of this machine can run at 0.75x of each other for hours, '
  'and unpinned runs landing on different cores would compare the cores), then at 2 unpinned (ours: `--threads`, '
  'OpenMP; LIGGGHTS: `mpirun -np`, domain decomposition along x), so each ratio compares runs close in time. '
  'Medians over the repeats; each repeat\'s own numbers are in the last columns.\n')
A('### Plate drag (the small scene, %d particles after the insertion, dt = %.4g s)\n' % (V['particles'], V['dt']))
A('Timing runs drag the plate %s mm (configs/liggghts_small_timing.yaml, the first part of the full drag, rest '
  'and ramp included); rate = particles x steps / wall time of the stepping (ours: `summary.json` '
  '`particle_steps_per_s`, the drag loop; LIGGGHTS: the `Loop time` lines of its log, both runs).\n'
  % re.search(r'distance_mm: (\S+)', open('configs/liggghts_small_timing.yaml').read()).group(1))
A('| workers | ours (median) | LIGGGHTS (median) | ours / LIGGGHTS (median of per-repeat ratios) | ours, each repeat | LIGGGHTS, each repeat |')
A('|---:|---:|---:|---:|---|---|')
for w, o, l, r in drag_rows:
    A('| %d | %.3e | %.3e | %.2fx | %s | %s |' % (w, med(o), med(l), med(r), fmt_list(o), fmt_list(l)))
if len(drag_rows) == 2 and drag_rows[0][1] and drag_rows[1][1]:
    A('\n2 vs 1 worker: ours %.2fx, LIGGGHTS %.2fx (medians).'
      % (med(drag_rows[1][1]) / med(drag_rows[0][1]), med(drag_rows[1][2]) / med(drag_rows[0][2])))
# contention seen in the data itself (a virtual machine's host can take a core without any
# load inside it): a 2-worker repeat under 1.2x its code's 1-worker median, or 2-worker repeats
# more than 25% apart
def contended(rows):
    if len(rows) != 2 or not rows[0][1] or not rows[1][1]:
        return False
    for k in (1, 2):
        one, two = rows[0][k], rows[1][k]
        if min(two) < 1.2 * med(one) or max(two) > 1.25 * min(two):
            return True
    return False
if loaded or contended(drag_rows):
    A('\nOn a machine whose 2 cores are not both free, 2 workers gain little or are slower than 1 in both '
      'codes: each step ends in a barrier (ours: OpenMP; LIGGGHTS: MPI halo exchange, which Open MPI '
      'busy-polls), so a worker descheduled by another process stalls the other one (docs/performance.md '
      'saw the same for ours). %s These 2-worker numbers measure the contention, not the codes; the '
      '1-worker ratio is the meaningful one here.'
      % ('The load average was above 0.5 at the start.' if loaded else
         'The load average inside the machine was low, but the 2-worker repeats show it: one is under '
         '1.2x its code\'s 1-worker median, or they are more than 25% apart (a virtual machine\'s host can '
         'take a core without any load showing inside it).'))
A('')
if any(r[1] for r in rest_rows):
    A('### Bed at rest, 15,000 particles (the core benchmark\'s LIGGGHTS reference bed)\n')
    A('Ours: `dem_bench speed --bed rest --n 15000 --variants full` (its settled tile copied 3 x 2, with the '
      'tile\'s spring history). LIGGGHTS: the same particle positions (`prepare.py rest` reads dem_bench\'s '
      'cached tile and copies it the same way), k_n 1e5, k_t 2.5e4, e 0.9, mu_s 0.3, mu_r 0.03 (mapped to epsd2 as in the law table below), dt 2.5e-6 s, '
      'the same walls, but **without the spring history** (a data file cannot carry it): its bed starts from '
      'zero tangential and rolling springs and slides by ~mu F_n / k_t before it is at rest again, so its '
      'contact count is close to ours but not equal. Steps per run: %s.\n' % meta.get('rest_steps', '?'))
    A('| workers | ours (median) | LIGGGHTS (median) | ours / LIGGGHTS | ours, each repeat | LIGGGHTS, each repeat |')
    A('|---:|---:|---:|---:|---|---|')
    for w, o, l, r in rest_rows:
        A('| %d | %.3e | %.3e | %.2fx | %s | %s |' % (w, med(o), med(l), med(r), fmt_list(o), fmt_list(l)))
    try:
        zl = [l.split() for l in open(os.path.join(out, 'rest_lig_w1_r1', 'log.liggghts'))
              if re.match(r'^\s+\d+\s+15000\s', l)]
        rows_c = open(os.path.join(out, 'rest_ours_w1_r1', 'speed.csv')).read().splitlines()
        zo = float(dict(zip(rows_c[0].split(','), rows_c[-1].split(',')))['contacts_per_particle'])
        A('\nContacts per particle (Z): ours %.2f at the end of its timed steps; LIGGGHTS %.2f at the start and '
          '%.2f after %s steps (`compute contact/atom`, summed, per particle).'
          % (zo, float(zl[0][3]) / 15000, float(zl[-1][3]) / 15000, zl[-1][0]))
    except (OSError, IndexError, KeyError, ValueError):
        pass

A('## Drag force: the same scene in both codes\n')
A('One full-length drag per code (%d particles, plate tip %.1f mm below the measured surface, %d particles '
  'removed for the plate in both codes; ours reported %d), 1 worker each. Measures as in '
  '`engine/analysis/drag_series.cpp`, computed the same way from both 200 Hz series: <F_D> and sigma_F over '
  'X = %.1f-%.1f mm, F_max over X = 0-%.1f mm and F_D at %.1f mm (the paper\'s 10 mm, scaled).\n'
  % (V['particles'], (V['surface'] - V['z0']) * 1e3, V['removed'], ours_sum.get('removed_for_insertion', -1),
     S0 * 1e3, S1 * 1e3, YX * 1e3, YX * 1e3))
sd_mean, rg_mean = spread('mean')
sd_sig, rg_sig = spread('sigma')
sd_rat, rg_rat = spread('ratio')
A('| measure | ours | LIGGGHTS | LIGGGHTS - ours | packing noise: std over %d beds of ours (range) |' % len(seeds_all) if len(seeds_all) > 1 else '| measure | ours | LIGGGHTS | LIGGGHTS - ours | packing noise |')
A('|---|---:|---:|---:|---:|')
A('| <F_D> (N) | %.4f | %.4f | %+.4f (%+.1f%%) | %.4f (%.4f) |' % (so['mean'], sl['mean'], sl['mean'] - so['mean'],
  100 * (sl['mean'] / so['mean'] - 1), sd_mean, rg_mean))
A('| sigma_F (N) | %.4f | %.4f | %+.4f | %.4f (%.4f) |' % (so['sigma'], sl['sigma'], sl['sigma'] - so['sigma'], sd_sig, rg_sig))
A('| sigma_F / <F_D> | %.3f | %.3f | %+.3f | |' % (so['sigma_over_mean'], sl['sigma_over_mean'],
  sl['sigma_over_mean'] - so['sigma_over_mean']))
A('| F_max / F_D(%.1f mm) | %.3f | %.3f | %+.3f | %.3f (%.3f) |' % (YX * 1e3, so['ratio'], sl['ratio'],
  sl['ratio'] - so['ratio'], sd_rat, rg_rat))
A('| samples in the steady window | %d | %d | | |' % (so['n'], sl['n']))
A('')
ext = json.load(open(ext_noise)) if ext_noise and os.path.exists(ext_noise) else None
A('Checks: our <F_D> recomputed here %.6f N, `summary.json` %.6f N; dt ours %.6g s, LIGGGHTS %.6g s; steps '
  'ours %d, LIGGGHTS %d + %d; particles ours %d, LIGGGHTS %d; 200 Hz samples ours %d, LIGGGHTS %d.\n'
  % (so['mean'], ours_sum['mean_drag_N'], ours_sum['dt_s'], V['dt'], ours_sum['steps'], V['relax_steps'],
     V['drag_steps'], ours_sum['particles'], V['particles'], len(Xo), len(Xl)))
if len(seeds_all) > 1:
    A('The packing-noise floor: our engine on %d beds that differ only in the falling bed\'s random seed (%s), '
      'each prepared, exported and dragged exactly as the bed above. Per seed:\n'
      % (len(seeds_all), ', '.join(n for n, _ in seeds_all)))
    A('| bed | <F_D> (N) | sigma_F (N) | F_max / F_D(yield) |')
    A('|---|---:|---:|---:|')
    for n, s in seeds_all:
        A('| %s | %.4f | %.4f | %.3f |' % (n, s['mean'], s['sigma'], s['ratio']))
    A('')
floor = None
if ext is not None:
    floor = (ext.get('mean_drag_N_std'), ext.get('sigma_drag_N_std'), ext.get('fmax_over_f10_std'))
    A('Packing-noise floor from `%s` (%s): std of <F_D> %s N, of sigma_F %s N, of F_max/F_D %s.\n'
      % (ext_noise, ext.get('source', 'external measurement'), *floor))
elif len(seeds_all) > 1:
    floor = (sd_mean, sd_sig, sd_rat)
if floor:
    for (key, label), sd in zip((('mean', '<F_D>'), ('sigma', 'sigma_F'), ('ratio', 'F_max/F_D')), floor):
        if sd is None:
            continue
        d = abs(sl[key] - so[key])
        A('- %s: the codes differ by %.3g, %.1f times the packing-noise standard deviation (%.3g): %s'
          % (label, d, d / sd if sd > 0 else float('inf'), sd,
             'within the packing noise.' if d <= 2 * sd else 'larger than the packing noise (more than 2 std).'))
    if ext is None:
        A('\nWith %d beds the standard deviation itself is uncertain by about %d%% (1/sqrt(2(n-1))).\n'
          % (len(seeds_all), round(100 / (2 * (len(seeds_all) - 1)) ** 0.5)))
    else:
        A('')
else:
    A('**The packing-noise floor was not measured in this run** (`LIG_NOISE_SEEDS` empty and no '
      '`LIG_NOISE_JSON`): the difference between the codes above cannot yet be called within or beyond '
      'the packing noise. As a scale only: sigma_F / sqrt(steady samples) = %.3g N is the statistical '
      'error of <F_D> from the force fluctuations alone if successive 200 Hz samples were independent '
      '(they are not: the true error is larger).\n' % (so['sigma'] / so['n'] ** 0.5))
# how long the two series stay together: both start from the same state, then diverge
n = min(len(Fo), len(Fl))
dif = np.abs(Fo[:n] - Fl[:n])
early = Xo[:n] <= 5e-3
A('The two series start from the same state and stay close at first (mean |F_ours - F_LIGGGHTS| = %.3f N '
  'over X = 0-5 mm, the ramp), then decorrelate as any two granular trajectories that differ in small terms '
  'do (%.3f N over the rest of the drag; the 200 Hz fluctuation itself, sigma_F, is %.3f N): only the '
  'statistics are comparable.\n' % (dif[early].mean(), dif[~early].mean(), so['sigma']))
A('Damping classes: %d radius classes; the largest deviation of a particle\'s mass from its class mean is '
  '%.1f%%, so eta_n and eta_t are within about %.1f%% of ours.\n'
  % (V['classes'], 100 * V['class_mass_spread'], 50 * V['class_mass_spread']))
A('![F_D(X) of both codes](%s)\n' % fig_rel)

A(open(os.path.join(os.path.dirname(__file__), 'physics.md')).read())
open(doc, 'w').write('\n'.join(L) + '\n')
print('report: wrote %s and %s' % (doc, fig))
