# Figures 5.18-5.20: assigned robots in EL's (off-line) solution and in ECA's (online)
# solution from its chunks, on the same team. Default connection rates for A-D (5.18);
# kappa = rho = 0.95 for C (5.19); intra-robot rate kappa = 1 for D (5.20).
study: assigned
description: Assigned robots, EL vs ECA, default and raised connection rates
figures: ["5.18", "5.19", "5.20"]
quick:
  - kind: learn_then_eca
    series: assigned-default
    apps: [A, B, C, D]
    robots: [5, 10, 15, 20, 25]
    seeds: [1]
    time_limit: 120
    online_time_limit: 2
  - kind: learn_then_eca
    series: assigned-rates095
    apps: [C]
    robots: [5, 10, 15, 20, 25]
    seeds: [1]
    params: {connect_rate: 0.95, cs_connect_rate: 0.95}
    time_limit: 120
    online_time_limit: 2
  - kind: learn_then_eca
    series: assigned-intra1
    apps: [D]
    robots: [5, 10, 15, 20, 25]
    seeds: [1]
    params: {connect_rate: 1.0}
    time_limit: 120
    online_time_limit: 2
full:
  - kind: learn_then_eca
    series: assigned-default
    apps: [A, B, C, D]
    robots: [5, 10, 15, 20, 25]
    seeds: [1]
    time_limit: 600
    online_time_limit: 5
  - kind: learn_then_eca
    series: assigned-rates095
    apps: [C]
    robots: [5, 10, 15, 20, 25]
    seeds: [1]
    params: {connect_rate: 0.95, cs_connect_rate: 0.95}
    time_limit: 600
    online_time_limit: 5
  - kind: learn_then_eca
    series: assigned-intra1
    apps: [D]
    robots: [5, 10, 15, 20, 25]
    seeds: [1]
    params: {connect_rate: 1.0}
    time_limit: 600
    online_time_limit: 5
