# Plate drag, medium: one to two hours per packing on 2 cores (run --estimate for this machine).
# Kobayakawa et al., Phys. Rev. E 98, 052907 (2018), scaled down less than the small scene;
# docs/results.md compares both with the paper. Scaled from the paper, and why:
#  - particles 2.5x larger (1.75-2.20 mm, uniform; paper 0.70-0.88 mm): same size ratio;
#  - container 200 x 70 x 70 mm (paper 540 x 240 x 200), bed about 45 mm deep, 90,000 particles;
#  - plate 20 mm wide, 60 mm tall, 5 mm thick, tip 30 mm = 15 D50 below the surface
#    (paper 100 D50): a wider flow wedge than the small scene, still coarser than the paper;
#  - k_n 2e4 N/m, k_t = k_n / 4 (overlap below 1e-4 d at this depth);
#  - dt = 0.16 t_c (paper t_c / 6);
#  - V = 0.1 m/s, ramp 0.1 s (paper); Froude number V^2 / (g d_tip) = 0.034, quasi-static;
#  - drag 130 mm: steady window 95-130 mm (the paper's last 28% of the drag), initial yield
#    0-25 mm = 12.5 D50 (paper 10 mm = 12.5 D50), phi_f in thirds of the first 108 mm.
name: plate-drag-medium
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
  hi_mm: [200, 70, 70]
  faces: [x-, x+, y-, y+, z-]
  material: wall
bed:
  falling:
    count: 90000
    region: {lo_mm: [0, 0, 3], hi_mm: [200, 70, 200]}
    sizes: {uniform: {d_min_mm: 1.75, d_max_mm: 2.20}}
    material: glass
    seed: 1
    initial_speed: 0.1
    mu_s0: 0.3
    mu_r0: 0.03
    settle_time: 0.35
    relax_kinetic: 1.0e-9
    max_relax_time: 0.5
    checkpoint_interval: 0.05
tools:
  - name: plate
    mesh: ../meshes/plate_medium.stl     # 5 (x) x 20 (y) x 60 (z) mm box, origin at the centre of its lower edge
    scale: 0.001
    material: plate
    position_mm: [30, 35, 0]
time_step: {fraction_of_contact_time: 0.16}
neighbor: {skin_fraction: 0.2, sort_every: 20}
output: {directory: out/plate-drag-medium, progress_interval: 30}
plate_drag:
  tool: plate
  depth_mm: 30
  speed: 0.1
  ramp_time: 0.1
  distance_mm: 130
  relax_time: 0.02
  steady_window_mm: [95, 130]
  yield_distance_mm: 25
  average_rate: 200
  phi_f_ranges_mm: [[0, 36], [36, 72], [72, 108]]
  checkpoint_interval: 0.05
  fields: {rate: 50, section_every: 10, spacing_d50: 1, width_d50: 1, phi_radius_d50: 4}   # docs/fields.md
sweep:
  packings:
    - {mu_s0: 0.0,  mu_r0: 0.0}
    - {mu_s0: 0.1,  mu_r0: 0.01}
    - {mu_s0: 0.3,  mu_r0: 0.03}
    - {mu_s0: 0.6,  mu_r0: 0.1}
    # packings 0, 1 and 3 gave phi_0 0.646, 0.631, 0.602, all above the phi_c their drags
    # point to (docs/results.md); rougher packings reach toward the paper's loosest (0.586)
    # and below: packing 4 gave 0.589
    - {mu_s0: 1.0,  mu_r0: 0.3}
    - {mu_s0: 2.0,  mu_r0: 1.0}
    # packing 5 gave 0.582, still above the phi_c of 0.573 the drags point to: friction alone
    # goes no lower (mu_s0 10, mu_r0 10 packs like 2, 1). A denser falling cloud does: the
    # same count inserted 125 mm tall (20% of its volume filled, instead of 13% over 197 mm)
    # and poured in four layers packed a 40 x 40 mm column of these grains at 0.569
    # (docs/results_notes.md)
    - {mu_s0: 2.0,  mu_r0: 1.0, layers: 4, region: {lo_mm: [0, 0, 3], hi_mm: [200, 70, 128]}}
