# A tiny plate drag for the CLI test: 1400 particles of 3 mm, a short drag. Seconds.
name: tiny-plate-drag
materials:
  - {name: glass, density: 2610}
  - {name: wall}
  - {name: plate}
interactions:
  - {pair: [glass, glass], kn: 1.0e4, kt: 2.5e3, e: 0.5, mu_s: 0.3, mu_r: 0.03}
  - {pair: [glass, wall],  kn: 1.0e4, kt: 2.5e3, e: 0.5, mu_s: 0.3, mu_r: 0.03}
  - {pair: [glass, plate], kn: 1.0e4, kt: 2.5e3, e: 0.5, mu_s: 0.3, mu_r: 0.03}
effects: [gravity, rotation, friction, rolling, walls, tools]
container:
  lo_mm: [0, 0, 0]
  hi_mm: [60, 27, 40]
  faces: [x-, x+, y-, y+, z-]
  material: wall
bed:
  falling:
    count: 1400
    region: {lo_mm: [0, 0, 2], hi_mm: [60, 27, 90]}
    sizes: {uniform: {d_min_mm: 2.8, d_max_mm: 3.2}}
    material: glass
    seed: 3
    initial_speed: 0.05
    mu_s0: 0.1
    mu_r0: 0.01
    settle_time: 0.15
    relax_kinetic: 1.0e-8
    max_relax_time: 0.3
    checkpoint_interval: 0.1   # a checkpoint mid-preparation, so the CLI test can interrupt it
tools:
  - name: plate
    mesh: ../../meshes/plate_small.stl
    scale: 0.001
    material: plate
    position_mm: [12, 13.5, 0]
time_step: {fraction_of_contact_time: 0.15}
output: {directory: out/tiny-plate-drag, progress_interval: 0}
plate_drag:
  tool: plate
  depth_mm: 12
  speed: 0.2
  ramp_time: 0.02
  distance_mm: 24
  relax_time: 0.01
  steady_window_mm: [14, 24]
  yield_distance_mm: 9
  average_rate: 400
  phi_f_ranges_mm: [[0, 6], [6, 12], [12, 18]]
  profile_bin_mm: 2
  checkpoint_interval: 0.02
  fields: {rate: 200, section_every: 5}
sweep:
  packings:
    - {mu_s0: 0.05, mu_r0: 0.005}
    # a layered pour from its own, lower region: the CLI test interrupts its first layer
    - {mu_s0: 0.5, mu_r0: 0.1, layers: 2, region: {lo_mm: [0, 0, 2], hi_mm: [60, 27, 70]}}
