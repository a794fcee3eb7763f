# Bullet coupling: the bed a heavy box is dropped on (tools/dem_bullet_examples.cpp `box`,
# tests/coupling/bullet_coupling_test.cpp). The box itself (24 x 24 x 12 mm, 30 g, a Bullet
# btRigidBody with a btBoxShape and a 12-triangle tool mesh of the same box) is built in code,
# so this scene has no tools: list; its tool material is `steel`.
# Small on purpose (about 800 spheres of 3.5-4.5 mm, five layers): k_n is soft (1e4 N/m;
# the box's weight then compresses a contact by about 1e-3 d) and dt = t_c / 10.
name: bullet-box-drop
materials:
  - {name: glass, density: 2610}
  - {name: wall}
  - {name: steel}
interactions:
  - {pair: [glass, glass], kn: 1.0e4, kt: 2.5e3, e: 0.5, mu_s: 0.3, mu_r: 0.03}
  - {pair: [glass, wall],  kn: 1.0e4, kt: 2.5e3, e: 0.5, mu_s: 0.3, mu_r: 0.03}
  - {pair: [glass, steel], kn: 1.0e4, kt: 2.5e3, e: 0.5, mu_s: 0.3, mu_r: 0.03}
effects: [gravity, rotation, friction, rolling, walls, tools]
container:
  lo_mm: [0, 0, 0]
  hi_mm: [48, 48, 80]
  faces: [x-, x+, y-, y+, z-]
  material: wall
bed:
  falling:
    count: 800
    region: {lo_mm: [0, 0, 3], hi_mm: [48, 48, 80]}
    sizes: {uniform: {d_min_mm: 3.5, d_max_mm: 4.5}}
    material: glass
    seed: 7
    initial_speed: 0.1
    mu_s0: 0.3
    mu_r0: 0.03
    settle_time: 0.12
    relax_kinetic: 1.0e-9
    max_relax_time: 0.3
time_step: {fraction_of_contact_time: 0.1}
neighbor: {skin_fraction: 0.2, sort_every: 20}
