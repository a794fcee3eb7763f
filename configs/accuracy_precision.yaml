# The precision of the pair results (precision.pair_results, docs/config.md "precision") on the
# small plate-drag scene: the reference runs single (the build's default), and the double
# point drags through the reference run's bed, so that only the rounding of each contact's
# result between the law and the sums differs. The noise floor comes from the reference
# repeated on three packings; the divergence of one bed's drag, from the reference repeated
# through its own bed with a step perturbed by a few parts in a million. Run it with
#   nice -n 5 build/tools/dem_accuracy_study configs/accuracy_precision.yaml --jobs 2 --threads 1
# The drag and its windows are the accuracy study's (configs/accuracy_small.yaml). Its results
# are kept in docs/precision_data/ and read in docs/precision.md (bench/pair_precision.sh).
scene: plate_drag_small.yaml
output: out/accuracy-precision
noise_seeds: [1, 2, 3]
reuse_bed: true
error_threshold: 2
drag:
  distance_mm: 40
  steady_window_mm: [25, 40]
  yield_distance_mm: 12.5
  phi_f_ranges_mm: [[5, 15], [15, 25]]
sweep:
  # double at the reference's step and at the control's: four drags through the bed in each
  # precision, so that the two are compared as samples, mean against mean
  pair_results: {precisions: [double], dt_fractions: [0.16, 0.160001, 0.160002, 0.160003]}
  # the control: the reference with its step changed by 6e-6 to 2e-5 of itself, through the
  # same bed. A perturbation that small changes no physics; what it moves is the chaotic
  # divergence of one bed's drag, the scale against which a deviation on that bed is read
  # (the packing noise is the scale across beds).
  dt_fraction: [0.160001, 0.160002, 0.160003]
