# Plate drag, small: the README's main job (under 5 minutes on 2 cores).
# Kobayakawa et al., Phys. Rev. E 98, 052907 (2018), scaled down; docs/results.md compares it
# with the paper. What was scaled from the paper, and why the physics survives:
#  - particles 3.75x larger (2.63-3.30 mm, uniform; the paper: 0.70-0.88 mm, D50 0.8 mm):
#    the same 0.70-0.88 size ratio, 8,600 particles instead of 3.3e7;
#  - container 150 x 45 x 60 mm (paper 540 x 240 x 200), bed about 30 mm deep;
#  - plate 15 mm wide, 40 mm tall, 5 mm thick (paper 40 x 140 x 5 mm), tip 18 mm = 6 D50
#    below the surface (paper 80 mm = 100 D50): the flow wedge is resolved by only a few
#    particles, which the paper reports blurs the shear band;
#  - k_n 2e4 N/m (paper 1e5; the overlap stays below 1e-4 d at this depth, so the grains are
#    still effectively rigid), k_t = k_n / 4 as in the paper;
#  - dt = 0.16 t_c (paper 1e-6 s = t_c / 6 for its particles and k_n);
#  - V = 0.1 m/s and ramp 0.1 s as in the paper: the Froude number V^2 / (g d_tip) is 0.057
#    (paper 0.013), still far below 1, so the drag stays quasi-static (rate-independent);
#  - drag 90 mm; windows in the paper's proportions of the drag: steady 65-90 mm (paper
#    260-360 of 360 mm), initial yield 0-37.5 mm = 12.5 D50 (paper 10 mm = 12.5 D50), phi_f
#    in three 20 mm ranges from 20 to 80 mm behind the start (paper 0-100-200-300 mm; the
#    first 20 mm hold the pile the plate builds before it reaches the steady state).
name: plate-drag-small
materials:
  - {name: glass, density: 2610}
  - {name: wall}
  - {name: plate}
interactions:
  - {pair: [glass, glass], kn: 2.0e4, kt: 5.0e3, e: 0.9, mu_s: 0.3, mu_r: 0.03}
  - {pair: [glass, wall],  kn: 2.0e4, kt: 5.0e3, e: 0.9, mu_s: 0.3, mu_r: 0.03}
  - {pair: [glass, plate], kn: 2.0e4, kt: 5.0e3, e: 0.9, mu_s: 0.3, mu_r: 0.03}
effects: [gravity, rotation, friction, rolling, walls, tools]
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
    checkpoint_interval: 0.05
tools:
  - name: plate
    mesh: ../meshes/plate_small.stl      # 5 (x) x 15 (y) x 40 (z) mm box, origin at the centre of its lower edge
    scale: 0.001
    material: plate
    position_mm: [25, 22.5, 0]           # x, y of the start; z is set from the measured surface
time_step: {fraction_of_contact_time: 0.16}
neighbor: {skin_fraction: 0.2, sort_every: 20}
output: {directory: out/plate-drag-small, progress_interval: 5}
plate_drag:
  tool: plate
  depth_mm: 18
  speed: 0.1
  ramp_time: 0.1
  distance_mm: 90
  relax_time: 0.02
  steady_window_mm: [65, 90]
  yield_distance_mm: 37.5
  average_rate: 200
  phi_f_ranges_mm: [[20, 40], [40, 60], [60, 80]]   # behind the start, past the first pile
  checkpoint_interval: 0.1
  fields: {rate: 50, section_every: 10, spacing_d50: 1, width_d50: 1, phi_radius_d50: 4}   # docs/fields.md
sweep:
  packings:        # friction during packing sets phi_0: lower friction packs denser
    - {mu_s0: 0.0,  mu_r0: 0.0}
    - {mu_s0: 0.05, mu_r0: 0.005}
    - {mu_s0: 0.1,  mu_r0: 0.01}
    - {mu_s0: 0.3,  mu_r0: 0.03}
    - {mu_s0: 0.6,  mu_r0: 0.1}
