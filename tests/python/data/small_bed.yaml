# The Python tests' scene (tests/python): 200 spheres poured into a 24 x 24 mm box and a
# host-driven plate lowered into them, small enough that the bit-identical comparison with
# the C++ host (reference_host.cpp) runs in well under a second on either side.
name: python-small-bed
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
  hi_mm: [24, 24, 40]
  faces: [x-, x+, y-, y+, z-]
  material: wall
bed:
  falling:
    count: 200
    region: {lo_mm: [0, 0, 0], hi_mm: [24, 24, 30]}
    sizes: {uniform: {d_min_mm: 2.7, d_max_mm: 3.3}}
    material: glass
    seed: 5
    initial_speed: 0.1
    mu_s0: 0.3
    mu_r0: 0.03
    settle_time: 0.08
    relax_kinetic: 1.0e-8
    max_relax_time: 0.1
tools:
  - name: plate
    mesh: ../../../meshes/plate_small.stl   # 5 x 15 x 40 mm, origin at the centre of its lower edge
    scale: 0.001
    material: plate
    position_mm: [12, 12, 12]
    motion: {kind: host}
    report: {point_mm: [0, 0, 0]}
time_step: {fraction_of_contact_time: 0.15}
neighbor: {skin_fraction: 0.2, sort_every: 20}
