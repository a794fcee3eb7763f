# The timing runs of the LIGGGHTS comparison: configs/liggghts_small.yaml with a 10 mm drag
# (the start of the full drag: the rest, the ramp (5 mm) and 5 mm at speed; the same particles and plate; a sixth
# of the CPU time). Its force measures are not used.
name: liggghts-small-timing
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
  file: {path: ../out/liggghts/bed.csv, material: glass}
tools:
  - name: plate
    mesh: ../meshes/plate_small.stl      # 5 (x) x 15 (y) x 40 (z) mm box, origin at the centre of its lower edge
    scale: 0.001
    material: plate
    position_mm: [25, 22.5, 0]           # x, y of the start; z is set from the measured surface
time_step: {fraction_of_contact_time: 0.16}
neighbor: {skin_fraction: 0.2, sort_every: 20}
output: {directory: out/liggghts/ours_timing, progress_interval: 10}
plate_drag:
  tool: plate
  depth_mm: 18
  speed: 0.1
  ramp_time: 0.1
  distance_mm: 10
  relax_time: 0.02
  steady_window_mm: [5, 10]          # the 10 samples at speed: the least a window may hold (study/plate_drag_checks.hpp)
  yield_distance_mm: 5
  average_rate: 200
  phi_f_ranges_mm: [[2, 10]]
  checkpoint_interval: 0      # no checkpoints: the timing compares the stepping only
