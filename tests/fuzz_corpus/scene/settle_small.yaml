# Bed settling, small: about 3000 glass spheres of 2 mm diameter fall into an open-top box
# 40 x 40 x 50 mm and settle by the falling method (Kobayakawa et al. 2018, §3). Contact
# parameters are the paper's Table I except k_n, k_t, softened 10x so the scene runs in about a
# minute on 2 cores (the contact time, and with it the step, grows as sqrt(10)).
# Keys and units: docs/config.md.
name: settle-small
materials:
  - {name: glass, density: 2610}   # kg/m^3
  - {name: wall}                   # no density: a wall material
interactions:
  - {pair: [glass, glass], kn: 1.0e4, kt: 2.5e3, e: 0.9, mu_s: 0.3, mu_r: 0.03}
  - {pair: [glass, wall],  kn: 1.0e4, kt: 2.5e3, e: 0.9, mu_s: 0.3, mu_r: 0.03}
effects: [gravity, rotation, friction, rolling, walls]
gravity: [0, 0, -9.81]
container:
  lo_mm: [0, 0, 0]
  hi_mm: [40, 40, 50]
  faces: [x-, x+, y-, y+, z-]      # open top
  material: wall
bed:
  falling:
    count: 3000
    region: {lo_mm: [0, 0, 5], hi_mm: [40, 40, 50]}
    sizes: {fixed: {d_mm: 2.0}}
    material: glass
    seed: 1
    initial_speed: 0.1             # m/s
    mu_s0: 0.3                     # packing friction (sets phi_0)
    mu_r0: 0.03
    settle_time: 0.15              # s
    relax_kinetic: 1.0e-9          # J per particle
    max_relax_time: 0.5            # s
time_step: {fraction_of_contact_time: 0.07}   # about 14 steps per contact
neighbor: {skin_fraction: 0.2, sort_every: 20}
output: {directory: out/settle-small, vtu_interval: 0.05, series_interval: 0.005, checkpoint_interval: 0.1, progress_interval: 2}
run: {duration: 0.0}
