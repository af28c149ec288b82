# Figures 5.16-5.17: EL's fitness, cost, complexity and assigned robots per generation, A and
# B at 25 robots, Table A.3's defaults (one run each, as in the dissertation). Each run
# writes its trace (trace: true) beside the CSV.
study: el_trace
description: EL traces at 25 robots (A, B)
figures: ["5.16", "5.17"]
quick:
  - kind: learn
    series: trace
    apps: [A, B]
    robots: [25]
    seeds: [1]
    trace: true
    time_limit: 300
full:
  - kind: learn
    series: trace
    apps: [A, B]
    robots: [25]
    seeds: [1, 2, 3]
    trace: true
    time_limit: 600
  - kind: learn             # keep evolving after the first complete solution, 200 generations
    series: trace-long
    apps: [A, B]
    robots: [25]
    seeds: [1]
    params: {generations: 200, no_improvement: 200, stop_when_complete: false}
    trace: true
    time_limit: 900
