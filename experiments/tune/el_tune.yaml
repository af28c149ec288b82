# EL's parameters (Table A.3) tuned per application by successive halving (docs/tuning.md):
#   build/bin/sbcorla tune --study experiments/tune/el_tune.yaml [--variant full]
# Every candidate runs EL (Algorithm 3, stopping at its first complete solution as in the
# dissertation) on the training teams; the defaults run in every round; the best of each
# application and the defaults then run on the test teams, seeds the tuning never saw.
# Not in experiments/ itself: scripts/experiments.sh runs every study there, and this is a
# tune file, not a study. experiments/tuned_vs_default.yaml is the comparison it generates.
tune: el_tune
description: EL's Table A.3 parameters tuned per application (A-D), against the defaults on unseen teams
quick:
  apps: [A, B, C, D]
  robots: [10, 15, 25]
  seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16]
  time_limit: 10
  candidates: 32
  eta: 2
  tune_seed: 1
  # search: the default space (docs/tuning.md): population, connect_rate, cs_connect_rate,
  # crossover_rate, mutation_rate, fitness_proportionate, tournament_rate, weight_cost,
  # weight_complexity, weight_robots
  # The test teams: other seeds, and a size (20) the tuning did not train on either.
  test: {robots: [10, 15, 20, 25], seeds: [101, 102, 103, 104, 105], time_limit: 10}
full:
  apps: [A, B, C, D]
  robots: [10, 15, 20, 25]
  seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27]
  time_limit: 30
  candidates: 81
  eta: 3
  tune_seed: 1
  test: {robots: [10, 15, 20, 25, 40], seeds: [101, 102, 103, 104, 105, 106, 107, 108, 109, 110], time_limit: 30}
