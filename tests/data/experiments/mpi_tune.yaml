tune: tiny
description: a tune small enough for a test
quick:
  apps: [A, D]
  robots: [5]
  seeds: [1, 2]
  time_limit: 2
  candidates: 4
  eta: 2
  tune_seed: 7
  params: {population: 16, generations: 4}
  search:
    crossover_rate: {min: 0.2, max: 1}
    mutation_rate: {min: 0.001, max: 0.2, log: true}
    fitness_proportionate: [true, false]
  test: {robots: [5], seeds: [11]}
