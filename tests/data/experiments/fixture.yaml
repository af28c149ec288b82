# The study behind fixture.csv (tests/plot_experiments_test.py): every series the plots know,
# on tiny teams. Regenerate with
#   build/bin/sbcorla experiment --study tests/data/experiments/fixture.yaml --out tests/data/experiments/fixture.csv
study: fixture
description: tiny runs of every plotted series
quick:
  - {kind: solve, series: time, apps: [A, B, C, D], robots: [3, 4], seeds: [1, 2], algorithms: [ca, ra],
     stop_at_first: true, time_limit: 1}
  - {kind: learn_then_eca, series: time, apps: [A, B, C, D], robots: [3, 4], seeds: [1, 2], stop_at_first: true,
     params: {population: 20, generations: 3}, time_limit: 1, online_time_limit: 1}
  - {kind: learn, series: el-time, apps: [A, B, C, D], robots: [3, 4], seeds: [1], time_limit: 1,
     params: {population: 20, generations: 2, stop_when_complete: false}}
  - {kind: learn, series: trace, apps: [A, B], robots: [5], seeds: [1], trace: true, time_limit: 1,
     params: {population: 20, generations: 5}}
  - {kind: learn_then_eca, series: assigned-default, apps: [A, B, C, D], robots: [3, 4], seeds: [1], time_limit: 1,
     online_time_limit: 0.2, params: {population: 20, generations: 3}}
  - {kind: learn_then_eca, series: assigned-rates095, apps: [C], robots: [3, 4], seeds: [1], time_limit: 1,
     online_time_limit: 0.2, params: {population: 20, generations: 3, connect_rate: 0.95, cs_connect_rate: 0.95}}
  - {kind: learn_then_eca, series: assigned-intra1, apps: [D], robots: [3, 4], seeds: [1], time_limit: 1,
     online_time_limit: 0.2, params: {population: 20, generations: 3, connect_rate: 1.0}}
  - {kind: solve, series: costs, apps: [A, B, C, D], robots: [3, 4], seeds: [1], algorithms: [ca, ra], time_limit: 0.2}
  - {kind: learn_then_eca, series: costs, apps: [A, B, C, D], robots: [3, 4], seeds: [1], time_limit: 1,
     online_time_limit: 0.2, params: {population: 20, generations: 3}}
  - {kind: learn, series: rates-inter, apps: [A, B, C, D], robots: [4], seeds: [1], time_limit: 1,
     params: {population: 20, generations: 3}, grid: {cs_connect_rate: [0.2, 1.0]}}
  - {kind: learn, series: rates-intra, apps: [A, B, C, D], robots: [4], seeds: [1], time_limit: 1,
     params: {population: 20, generations: 3}, grid: {connect_rate: [0.2, 1.0]}}
  - {kind: learn, series: rates-both, apps: [A, B, C, D], robots: [4], seeds: [1], time_limit: 1,
     params: {population: 20, generations: 3}, zip: {connect_rate: [0.2, 1.0], cs_connect_rate: [0.2, 1.0]}}
  - {kind: learn, series: weights, apps: [A, B, C, D], robots: [4], seeds: [1], time_limit: 1,
     params: {population: 20, generations: 3}, zip: {weight_complexity: [0, 0.8], weight_robots: [0.8, 0]}}
  - {kind: learn, series: mutation, apps: [A, B, C, D], robots: [3, 4], seeds: [1], time_limit: 1,
     params: {population: 20, generations: 3}, grid: {mutation_rate: [0, 0.1]}}
  - {kind: learn_then_eca, series: gen-default, apps: [A, B], robots: [3, 4], seeds: [1], time_limit: 1,
     online_time_limit: 0.2, params: {population: 20}}
  - {kind: learn_then_eca, series: gen-long, apps: [A, B], robots: [3, 4], seeds: [1], time_limit: 1,
     online_time_limit: 0.2, params: {population: 20, generations: 1000, no_improvement: 200}}
full:
  - {kind: solve, apps: [A], robots: [3], seeds: [1], algorithms: [ca]}
