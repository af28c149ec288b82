# Application D (limited resource), 25 robots: the reference beacon of the helpers r2 and
# r3 (type comm+own+ref) localises them half the time, not 99% as declared. Their own
# localisation (0.97) is the reliable alternative; the needy robots they help depend on it
# too. docs/online_simulation.md.
generate: {app: D, robots: 25, seed: 1}
min_success: 0.75
episodes: 50
seed: 1
truth:
  - {schema: ps_beacon, type: comm+own+ref, success: 0.5}
events:
  - {episode: 10, event: leave, robot: r10}
  - {episode: 20, event: join, robot: {id: r26, sensors: [comm, own]}}
  - {episode: 25, event: sensor_failed, robot: r6, sensor: own}
  - {episode: 35, event: sensor_repaired, robot: r6, sensor: own}
