# Application A (transportation), 25 robots: GPS on the robots with GPS, laser and camera
# (type camera+comm+gps+laser, 5 robots) works half the time, not 99% as declared. Their
# laser localisation (0.97) is the reliable alternative. docs/online_simulation.md.
generate: {app: A, robots: 25, seed: 1}
min_success: 0.75
episodes: 50
seed: 1
truth:
  - {schema: ps1_gps, type: camera+comm+gps+laser, success: 0.5}
events:
  - {episode: 10, event: leave, robot: r8}
  - {episode: 20, event: join, robot: {id: r26, sensors: [gps, laser, camera, comm]}}
  - {episode: 25, event: sensor_failed, robot: r2, sensor: camera}
  - {episode: 35, event: sensor_repaired, robot: r2, sensor: camera}
