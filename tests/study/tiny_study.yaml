# The accuracy study's machinery on a tiny scene (tests/study/accuracy_study_test.cpp): two
# noise repeats and two swept settings, one that reuses the reference bed and one that
# prepares its own.
scene: tiny_scene.yaml
output: out/tiny-accuracy-study
noise_seeds: [1, 2]
sweep:
  dt_fraction: [0.1]
  skin_fraction: [0.4]
