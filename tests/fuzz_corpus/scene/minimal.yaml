name: t
materials:
  - {name: glass, density: 2610}
  - {name: wall}
interactions:
  - {pair: [glass, glass], kn: 1.0e5, kt: 2.5e4, e: 0.9, mu_s: 0.3, mu_r: 0.03}
  - {pair: [glass, wall], kn: 1.0e5, kt: 2.5e4, e: 0.9, mu_s: 0.3, mu_r: 0.03}
effects: [gravity, rotation, friction, rolling, walls]
container:
  lo_mm: [0, 0, 0]
  hi: [0.05, 0.03, 0.04]
  faces: [x-, x+, y-, y+, z-]
  material: wall
time_step: {fraction_of_contact_time: 0.05}
neighbor: {skin_mm: 0.1, sort_every: 10}
bed:
  falling:
    count: 100
    region: {lo: [0, 0, 0], hi: [0.05, 0.03, 0.04]}
    sizes: {uniform: {d_min_mm: 1.0, d_max_mm: 1.2}}
    material: glass
    seed: 1
    initial_speed: 0.1
    mu_s0: 0.3
    mu_r0: 0.03
    settle_time: 0.1
    relax_kinetic: 1.0e-9
    max_relax_time: 0.1
run: {duration: 0.1}
