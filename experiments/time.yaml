# Figures 5.2-5.12: pre-processing time (EL, CA, RA) and time to the first online solution
# (ECA, CA, RA), A-D at 5-25 robots, the dissertation's five runs per point (five seeds here:
# five teams). CA and RA stop at their first solution; a run that finds none within the
# time limit is "off the chart" (the dissertation's CA ran two days on D at 15 robots).
study: time
description: Pre-processing time and time to the first online solution, CA, RA, EL and ECA
figures: ["5.2", "5.3", "5.4", "5.5", "5.6", "5.7", "5.8", "5.9", "5.10", "5.11", "5.12"]
quick:
  - kind: solve
    series: time
    apps: [A, B, C, D]
    robots: [5, 10, 15, 20]
    seeds: [1, 2, 3]
    algorithms: [ca, ra]
    stop_at_first: true
    time_limit: 5
  - kind: learn_then_eca      # EL's pre-processing, then ECA's first solution on the same team
    series: time
    apps: [A, B, C, D]
    robots: [5, 10, 15, 20]
    seeds: [1, 2, 3]
    algorithms: [eca]
    stop_at_first: true
    time_limit: 60
    online_time_limit: 5
full:
  - kind: solve
    series: time
    apps: [A, B, C, D]
    robots: [5, 10, 15, 20, 25]
    seeds: [1, 2, 3, 4, 5]
    algorithms: [ca, ra]
    stop_at_first: true
    time_limit: 60
  - kind: learn_then_eca
    series: time
    apps: [A, B, C, D]
    robots: [5, 10, 15, 20, 25]
    seeds: [1, 2, 3, 4, 5]
    algorithms: [eca]
    stop_at_first: true
    time_limit: 300
    online_time_limit: 60
