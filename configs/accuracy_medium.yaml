# Accuracy study of the medium plate-drag scene (issue 6; docs/accuracy.md). Hours: each point
# is a medium drag (dem_plate_drag configs/plate_drag_medium.yaml --estimate). Not run yet.
#   nice -n 5 build/tools/dem_accuracy_study configs/accuracy_medium.yaml --jobs 2 --threads 1
scene: plate_drag_medium.yaml
output: out/accuracy-medium
noise_seeds: [1, 2, 3]
reuse_bed: true
error_threshold: 2
sweep:
  dt_fraction: [0.02, 0.05, 0.1, 0.1667, largest_stable]
  kn: [1.0e3, 1.0e4, 1.0e5, 1.0e6]
  size_scale: [0.8, 1.25]
  skin_fraction: [0.1, 0.4]
  effects_off: [rolling, rotation]
