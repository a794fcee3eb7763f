# The bed of the LIGGGHTS comparison (bench/liggghts/run_compare.sh): the falling bed of
# configs/plate_drag_small.yaml exactly (same particles, container, law and packing), prepared
# by dem_run with a run of zero duration; its final snapshot (out/liggghts/bed/
# particles_000000.vtu) is exported by bench/liggghts/prepare.py to the particle file that
# both codes read (configs/liggghts_small.yaml and the LIGGGHTS data file).
name: liggghts-small-bed
materials:
  - {name: glass, density: 2610}
  - {name: wall}
interactions:
  - {pair: [glass, glass], kn: 2.0e4, kt: 5.0e3, e: 0.9, mu_s: 0.3, mu_r: 0.03}
  - {pair: [glass, wall],  kn: 2.0e4, kt: 5.0e3, e: 0.9, mu_s: 0.3, mu_r: 0.03}
effects: [gravity, rotation, friction, rolling, walls]
container:
  lo_mm: [0, 0, 0]
  hi_mm: [150, 45, 60]
  faces: [x-, x+, y-, y+, z-]
  material: wall
bed:
  falling:
    count: 8600
    region: {lo_mm: [0, 0, 3], hi_mm: [150, 45, 130]}
    sizes: {uniform: {d_min_mm: 2.63, d_max_mm: 3.30}}
    material: glass
    seed: 1
    initial_speed: 0.1
    mu_s0: 0.3
    mu_r0: 0.03
    settle_time: 0.3
    relax_kinetic: 1.0e-8
    max_relax_time: 0.4
time_step: {fraction_of_contact_time: 0.16}
neighbor: {skin_fraction: 0.2, sort_every: 20}
output: {directory: out/liggghts/bed, vtu_interval: 1.0, progress_interval: 10}
run: {duration: 0}
