# The embedding API's example host (tools/dem_host_example.cpp): a small bed and one plate
# the host drives (motion kind host). The host lowers the plate's tip 8 mm into the bed, then
# drags it 30 mm along +x at 0.1 m/s, k DEM substeps per call, printing the mean force and
# torque of each interval. About 1500 spheres of 2.7-3.3 mm, soft k_n (1e4 N/m), dt = 0.15 t_c.
name: host-example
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
  hi_mm: [80, 30, 80]
  faces: [x-, x+, y-, y+, z-]
  material: wall
bed:
  falling:
    count: 1500
    region: {lo_mm: [0, 0, 3], hi_mm: [80, 30, 80]}
    sizes: {uniform: {d_min_mm: 2.7, d_max_mm: 3.3}}
    material: glass
    seed: 3
    initial_speed: 0.1
    mu_s0: 0.3
    mu_r0: 0.03
    settle_time: 0.12
    relax_kinetic: 1.0e-9
    max_relax_time: 0.3
tools:
  - name: plate
    mesh: ../meshes/plate_small.stl      # 5 (x) x 15 (y) x 40 (z) mm, origin at the centre of its lower edge
    scale: 0.001
    material: plate
    position_mm: [20, 15, 60]            # above the bed; the host lowers it
    motion: {kind: host}
    report: {point_mm: [0, 0, 0]}        # torques about the plate's lower edge
time_step: {fraction_of_contact_time: 0.15}
neighbor: {skin_fraction: 0.2, sort_every: 20}
