# @package _global_
# E6 (SPEC 5, 4.6): does SnP lower the error of mass-constrained picking?
# Training picks at several apertures, a fitted model m = N(w) per picking method (GI
# and SnP each pick differently at the same w), then picks to target masses with the
# inverted model: plastic herbs (train 20 per w at 20..60 mm; targets 8, 10, 12 g, 20
# trials) and wild rocket (train 10 per w at 20, 30, 40 mm; targets 15, 20 g, 10 trials).
# The wild-rocket models are saved in ${models_dir} for E7.  skill.kind=monotone swaps
# the least-squares line for an isotonic curve.
#   python -m pbtangle experiment=e6_mass_skill [trials_scale=0.25]
experiment:
  name: e6_mass_skill
  workers: 1  # parts at a time: experiment.workers=2 trains both plants at once (one core each)
  question: does SnP lower the error of mass-constrained picking?
  parts:
    - run: e6_train_plastic_herb
      min_sweep: 3  # a fit needs 3 training picks: a shrunk run (sweep_limit, smoke) keeps 3 apertures
    - fit: {results: e6_train_plastic_herb, where: {strategy: gi}, model: e6_plastic_herb_gi, material: plastic_herb}
    - fit: {results: e6_train_plastic_herb, where: {strategy: snp}, model: e6_plastic_herb_snp, material: plastic_herb}
    - run: e6_target_plastic_herb
      needs: [e6_plastic_herb_gi, e6_plastic_herb_snp]
    - run: e6_train_wild_rocket
      min_sweep: 3  # a fit needs 3 training picks: a shrunk run (sweep_limit, smoke) keeps 3 apertures
    - fit: {results: e6_train_wild_rocket, where: {strategy: gi}, model: e6_wild_rocket_gi, material: wild_rocket}
    - fit: {results: e6_train_wild_rocket, where: {strategy: snp}, model: e6_wild_rocket_snp, material: wild_rocket}
    - run: e6_target_wild_rocket
      needs: [e6_wild_rocket_gi, e6_wild_rocket_snp]
