# Application C (formation), 25 robots: GPS works half the time, not 99% as declared, on
# every robot that has it (in C every robot is a type of its own: its follow_ri sensor).
# The camera's landmarks (0.97) and odometry (0.9) are the alternatives.
# docs/online_simulation.md.
generate: {app: C, robots: 25, seed: 1}
min_success: 0.8
prior_strength: 10
episodes: 50
seed: 1
truth:
  - {schema: ps_gps, success: 0.5}
events:
  - {episode: 10, event: leave, robot: r25}
  - {episode: 20, event: join, robot: {id: r26, sensors: [comm, follow_r25, link_r24_r25]}}
  - {episode: 25, event: sensor_failed, robot: r3, sensor: camera}
  - {episode: 35, event: sensor_repaired, robot: r3, sensor: camera}
