# Figures 5.21-5.24: solution cost of ECA (from EL's chunks, same team), CA and RA, A-D at
# 5-25 robots, one run per point. Every solver gets the same time limit; CA's and RA's answer
# is their best when it runs out (CA enumerates n! orderings).
# The exact solver joins through optional_algorithms (a build without it leaves its runs
# out with a warning): proven optima where its flow model is tractable (C, D, small teams),
# else its best incumbent with the proven bound in the stats.
study: costs
description: Solution costs, ECA vs CA vs RA (and the exact optimum where available)
figures: ["5.21", "5.22", "5.23", "5.24"]
quick:
  - kind: solve
    series: costs
    apps: [A, B, C, D]
    robots: [5, 10, 15, 20, 25]
    seeds: [1]
    algorithms: [ca, ra]
    optional_algorithms: [exact]
    time_limit: 3
  - kind: learn_then_eca
    series: costs
    apps: [A, B, C, D]
    robots: [5, 10, 15, 20, 25]
    seeds: [1]
    algorithms: [eca]
    time_limit: 120
    online_time_limit: 3
full:
  - kind: solve
    series: costs
    apps: [A, B, C, D]
    robots: [5, 10, 15, 20, 25]
    seeds: [1]
    algorithms: [ca, ra]
    optional_algorithms: [exact]
    time_limit: 30
  - kind: learn_then_eca
    series: costs
    apps: [A, B, C, D]
    robots: [5, 10, 15, 20, 25]
    seeds: [1]
    algorithms: [eca]
    time_limit: 600
    online_time_limit: 30
