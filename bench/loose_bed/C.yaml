name: loose-C
materials:
  - {name: glass, density: 2610}
  - {name: wall}
interactions:
  - {pair: [glass, glass], kn: 2.0e4, kt: 5.0e3, e: 0.9, mu_s: 0.3, mu_r: 0.03}
  - {pair: [glass, wall],  kn: 2.0e4, kt: 5.0e3, e: 0.9, mu_s: 0.3, mu_r: 0.03}
effects: [gravity, rotation, friction, rolling, walls]
gravity: [0, 0, -9.81]
container:
  lo_mm: [0, 0, 0]
  hi_mm: [40, 40, 250]
  faces: [x-, x+, y-, y+, z-]
  material: wall
bed:
  falling:
    count: 10300
    region: {lo_mm: [0, 0, 3], hi_mm: [40, 40, 125]}
    sizes: {uniform: {d_min_mm: 1.75, d_max_mm: 2.20}}
    material: glass
    seed: 1
    initial_speed: 0.1
    mu_s0: 10
    mu_r0: 10
    settle_time: 0.35
    relax_kinetic: 1.0e-9
    max_relax_time: 0.5
time_step: {fraction_of_contact_time: 0.16}
neighbor: {skin_fraction: 0.2, sort_every: 20}
output: {directory: out/loose_bed/C, progress_interval: 30}
run: {duration: 0.0}
