# Accuracy study of the small plate-drag scene (issue 6; docs/accuracy.md, keys in
# docs/config.md "Accuracy study"). From the scene's own settings (dt = 0.16 t_c,
# k_n = 2e4 N/m, D50 2.97 mm, skin 0.2 d_min, rotation and rolling on), one setting at a time.
#   nice -n 5 build/tools/dem_accuracy_study configs/accuracy_small.yaml --jobs 2 --threads 1
# The drag is shortened to 40 mm for every point (the scene's is 90 mm), so that the whole
# study fits in about an hour of two cores; the windows below keep the scene's proportions
# loosely: steady state over the last 15 mm, initial yield over the first 12.5 mm.
scene: plate_drag_small.yaml
output: out/accuracy-small
noise_seeds: [1, 2, 3]       # the reference repeated with three bed seeds: the noise floor
reuse_bed: true              # the dt and k_n points drag through the reference run's bed
error_threshold: 2           # a deviation is an error above 2 noise spreads
drag:
  distance_mm: 40
  steady_window_mm: [25, 40]
  yield_distance_mm: 12.5
  phi_f_ranges_mm: [[5, 15], [15, 25]]
sweep:
  dt_fraction: [0.02, 0.05, 0.1, 0.1667, largest_stable]   # the paper's 1/50, 1/20, 1/10, 1/6
  kn: [1.0e3, 1.0e4, 1.0e5, 1.0e6]                          # the paper's explored range, N/m
  size_scale: [0.8, 1.25]                                    # D50 2.37 and 3.71 mm
  skin_fraction: [0.1, 0.4]
  effects_off: [rolling, rotation]
