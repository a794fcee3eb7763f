# Bullet coupling: an excavator bucket on a Bullet hinge motor scooping through a bed
# (tools/dem_bullet_examples.cpp `bucket`). The bucket is meshes/bucket.stl at half size
# (50 mm wide, wrap radius 30 mm, zero-thickness shell with teeth); its Bullet body (mass,
# centre of mass and inertia of the shell, the hinge about its wrap axis, the motor) is built in
# code and bound to this scene's host-driven tool. About 1700 spheres of 3.5-4.5 mm, about
# 20 mm deep; soft k_n (1e4 N/m), dt = t_c / 10.
name: bullet-bucket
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
  hi_mm: [110, 60, 90]
  faces: [x-, x+, y-, y+, z-]
  material: wall
bed:
  falling:
    count: 1700
    region: {lo_mm: [0, 0, 3], hi_mm: [110, 60, 90]}
    sizes: {uniform: {d_min_mm: 3.5, d_max_mm: 4.5}}
    material: glass
    seed: 11
    initial_speed: 0.1
    mu_s0: 0.3
    mu_r0: 0.03
    settle_time: 0.12
    relax_kinetic: 1.0e-9
    max_relax_time: 0.3
tools:
  - name: bucket
    mesh: ../meshes/bucket.stl   # wrap about the y axis through the origin, opening +x and up
    scale: 0.0005
    material: steel
    position_mm: [55, 30, 60]    # replaced by the Bullet body's pose
    motion: {kind: host}
time_step: {fraction_of_contact_time: 0.1}
neighbor: {skin_fraction: 0.2, sort_every: 20}
