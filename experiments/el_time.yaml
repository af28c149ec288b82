# Figures 5.13-5.15: EL's time per generation (A-D at 5-25 robots; A and B up to 100) and
# the time to harvest first-level chunks and build second-level chunks. EL keeps evolving
# for a fixed number of generations (stop_when_complete false) so that every run measures
# the same number of generations.
study: el_time
description: EL time per generation, harvesting and second-level chunk time
figures: ["5.13", "5.14", "5.15"]
quick:
  - kind: learn
    series: el-time
    apps: [A, B, C, D]
    robots: [5, 10, 15, 20, 25]
    seeds: [1, 2]
    params: {generations: 3, no_improvement: 100, stop_when_complete: false}
    time_limit: 120
  - kind: learn
    series: el-time
    apps: [A, B]
    robots: [50]
    seeds: [1]
    params: {generations: 2, no_improvement: 100, stop_when_complete: false}
    time_limit: 120
full:
  - kind: learn
    series: el-time
    apps: [A, B, C, D]
    robots: [5, 10, 15, 20, 25]
    seeds: [1, 2, 3, 4, 5]
    params: {generations: 5, no_improvement: 100, stop_when_complete: false}
    time_limit: 300
  - kind: learn
    series: el-time
    apps: [A, B]
    robots: [50, 100]
    seeds: [1, 2, 3, 4, 5]
    params: {generations: 5, no_improvement: 100, stop_when_complete: false}
    time_limit: 300
