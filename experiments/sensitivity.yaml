# Figures 5.25-5.35: EL's sensitivity to its parameters, every other parameter at Table A.3's
# default, one run per point (seed 1), as in the dissertation.
#   5.25-5.28  assigned robots at 15 robots against the connection rates: inter-robot rho
#              (cs_connect_rate) with kappa 0.8, intra-robot kappa (connect_rate) with rho 0.8,
#              and both together
#   5.29       assigned robots at 15 robots against the complexity weight w_x, with
#              w_u = 0.8 - w_x (w_c 0.2, w_q 0)
#   5.30-5.32  cost, complexity and assigned robots of EL's solution against the mutation rate
#   5.33-5.35  MAX_GENERATION 1000 / MAX_NO_IMPROVEMENT 200 against the defaults 100 / 20:
#              generations, longest stretch without improvement, assigned robots (EL and ECA)
study: sensitivity
description: EL sensitivity to connection rates, fitness weights, mutation rate and generations
figures: ["5.25", "5.26", "5.27", "5.28", "5.29", "5.30", "5.31", "5.32", "5.33", "5.34", "5.35"]
quick:
  - {kind: learn, series: rates-inter, apps: [A, B, C, D], robots: [15], seeds: [1], time_limit: 120,
     grid: {cs_connect_rate: [0.1, 0.3, 0.5, 0.8, 1.0]}}
  - {kind: learn, series: rates-intra, apps: [A, B, C, D], robots: [15], seeds: [1], time_limit: 120,
     grid: {connect_rate: [0.1, 0.3, 0.5, 0.8, 1.0]}}
  - {kind: learn, series: rates-both, apps: [A, B, C, D], robots: [15], seeds: [1], time_limit: 120,
     zip: {connect_rate: [0.1, 0.3, 0.5, 0.8, 1.0], cs_connect_rate: [0.1, 0.3, 0.5, 0.8, 1.0]}}
  - {kind: learn, series: weights, apps: [A, B, C, D], robots: [15], seeds: [1], time_limit: 120,
     zip: {weight_complexity: [0, 0.2, 0.4, 0.6, 0.8], weight_robots: [0.8, 0.6, 0.4, 0.2, 0]}}
  - {kind: learn, series: mutation, apps: [A, B, C, D], robots: [5, 10, 15, 20], seeds: [1], time_limit: 120,
     grid: {mutation_rate: [0, 0.01, 0.1]}}
  - {kind: learn_then_eca, series: gen-default, apps: [A, B], robots: [5, 10, 15], seeds: [1], time_limit: 120,
     online_time_limit: 2}
  - {kind: learn_then_eca, series: gen-long, apps: [A, B], robots: [5, 10, 15], seeds: [1], time_limit: 120,
     online_time_limit: 2, params: {generations: 1000, no_improvement: 200}}
full:
  - {kind: learn, series: rates-inter, apps: [A, B, C, D], robots: [15], seeds: [1], time_limit: 300,
     grid: {cs_connect_rate: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]}}
  - {kind: learn, series: rates-intra, apps: [A, B, C, D], robots: [15], seeds: [1], time_limit: 300,
     grid: {connect_rate: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]}}
  - {kind: learn, series: rates-both, apps: [A, B, C, D], robots: [15], seeds: [1], time_limit: 300,
     zip: {connect_rate: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0],
           cs_connect_rate: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]}}
  - {kind: learn, series: weights, apps: [A, B, C, D], robots: [15], seeds: [1], time_limit: 300,
     zip: {weight_complexity: [0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8],
           weight_robots: [0.8, 0.7, 0.6, 0.5, 0.4, 0.3, 0.2, 0.1, 0]}}
  - {kind: learn, series: mutation, apps: [A, B, C, D], robots: [5, 10, 15, 20, 25], seeds: [1], time_limit: 300,
     grid: {mutation_rate: [0, 0.005, 0.01, 0.05, 0.1]}}
  - {kind: learn_then_eca, series: gen-default, apps: [A, B], robots: [5, 10, 15, 20, 25], seeds: [1],
     time_limit: 300, online_time_limit: 5}
  - {kind: learn_then_eca, series: gen-long, apps: [A, B], robots: [5, 10, 15, 20, 25], seeds: [1],
     time_limit: 300, online_time_limit: 5, params: {generations: 1000, no_improvement: 200}}
