# Plate drag, the paper's scene exactly: Kobayakawa et al., Phys. Rev. E 98, 052907 (2018),
# Table I and §3. Valid and estimable (dem_plate_drag configs/paper_full.yaml --estimate);
# far too large for a 2-core machine (the paper ran 10 days on 1296 cores).
name: plate-drag-paper
materials:
  - {name: glass, density: 2610}
  - {name: wall}
  - {name: plate}
interactions:
  - {pair: [glass, glass], kn: 1.0e5, kt: 2.5e4, e: 0.9, mu_s: 0.3, mu_r: 0.03}
  - {pair: [glass, wall],  kn: 1.0e5, kt: 2.5e4, e: 0.9, mu_s: 0.3, mu_r: 0.03}
  - {pair: [glass, plate], kn: 1.0e5, kt: 2.5e4, e: 0.9, mu_s: 0.3, mu_r: 0.03}
effects: [gravity, rotation, friction, rolling, walls, tools]
container:
  lo_mm: [0, 0, 0]
  hi_mm: [540, 240, 200]
  faces: [x-, x+, y-, y+, z-]
  material: wall
bed:
  falling:
    count: 33312117              # the paper's largest run (phi_0 = 0.638)
    region: {lo_mm: [0, 0, 2], hi_mm: [540, 240, 320]}
    # Fig. 2: number-based, 0.70-0.88 mm, D50 0.8 mm, D60/D10 = 1.1
    sizes: {table_mm: [[0.70, 0.0], [0.74, 0.10], [0.78, 0.35], [0.80, 0.50], [0.82, 0.62], [0.85, 0.85], [0.88, 1.0]]}
    material: glass
    seed: 1
    initial_speed: 0.1
    mu_s0: 0.0
    mu_r0: 0.0
    settle_time: 0.3
    relax_kinetic: 1.0e-12
    max_relax_time: 0.5
    checkpoint_interval: 0.01
tools:
  - name: plate
    mesh: ../meshes/plate.stl            # 5 (x) x 40 (y) x 140 (z) mm, origin at the centre of its lower edge
    scale: 0.001
    material: plate
    position_mm: [90, 120, 0]
time_step: {dt: 1.0e-6}
neighbor: {skin_fraction: 0.2, sort_every: 20}
output: {directory: out/plate-drag-paper, progress_interval: 60}
plate_drag:
  tool: plate
  depth_mm: 80
  speed: 0.1
  ramp_time: 0.1
  distance_mm: 360
  relax_time: 0.02
  steady_window_mm: [260, 360]
  yield_distance_mm: 10
  average_rate: 200
  phi_f_ranges_mm: [[0, 100], [100, 200], [200, 300]]
  checkpoint_interval: 0.01
