# Accuracy study of the medium plate-drag scene (issue 6; docs/accuracy.md, keys in
# docs/config.md "Accuracy study"). From the scene's own settings (dt = 0.16 t_c,
# k_n = 2e4 N/m, D50 1.975 mm, skin 0.2 d_min, rotation and rolling on), one setting at a time.
#   nice -n 19 build/tools/dem_accuracy_study configs/accuracy_medium.yaml --jobs 1 --threads 2
# The drag is shortened to 60 mm for every point (the scene's is 130 mm), which halves the
# study's work; it is still at most 4.8e11 particle-steps (--list prints each point's), about
# 13 hours of both cores, so it runs over several sessions: started again, the study keeps
# its finished points and resumes the unfinished ones from their checkpoints. One point at a
# time on both cores: on this 2-core machine two points at once (one core each) ran at 2.4e6
# particle-steps/s each, 4.8e6 together, where one medium drag runs at 1.0e7 on 2 threads and
# 6.2e6 on 1. The windows keep the small study's shape: steady state over the last 20 mm,
# initial yield over the scene's first 25 mm (12.5 D50).
scene: plate_drag_medium.yaml
output: out/accuracy-medium
noise_seeds: [1, 2, 3, 4, 5] # the reference repeated with five bed seeds: the noise floor
reuse_bed: true              # the dt and k_n points drag through the reference run's bed
error_threshold: 2           # a deviation is an error above 2 noise spreads
drag:
  distance_mm: 60
  steady_window_mm: [40, 60]
  yield_distance_mm: 25
  phi_f_ranges_mm: [[5, 20], [20, 35]]
sweep:
  dt_fraction: [0.02, 0.05, 0.1, 0.1667, largest_stable]   # the paper's 1/50, 1/20, 1/10, 1/6
  kn: [1.0e3, 1.0e4, 1.0e5, 1.0e6]                          # the paper's explored range, N/m
  size_scale: [0.8, 1.25]                                    # D50 1.58 and 2.47 mm
  skin_fraction: [0.1, 0.4]
  effects_off: [rolling, rotation]
