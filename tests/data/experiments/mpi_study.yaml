study: mpi_small
description: A small study of deterministic runs, run in one process and over MPI ranks (tests/cluster)
quick:
  - kind: solve
    apps: [A, B, C, D]
    robots: [5, 8]
    seeds: [1, 2]
    algorithms: [ca, ra]
    params: {trials: 20}
    time_limit: 5
  - kind: learn
    apps: [C]
    robots: [5]
    seeds: [1]
    params: {population: 40, generations: 10}
    time_limit: 5
