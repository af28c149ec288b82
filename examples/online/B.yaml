# Application B (box pushing), 25 robots: the sonar's box measurement on the robots with
# laser, camera and sonar (type camera+comm+laser+sonar, 9 robots) works 40% of the time,
# not 90% as declared. Their laser (0.98) is the reliable alternative.
# docs/online_simulation.md.
generate: {app: B, robots: 25, seed: 1}
min_success: 0.7
prior_strength: 10
episodes: 50
seed: 1
truth:
  - {schema: ps_box_sonar, type: camera+comm+laser+sonar, success: 0.4}
events:
  - {episode: 10, event: leave, robot: r3}
  - {episode: 20, event: join, robot: {id: r26, sensors: [laser, camera, sonar, comm]}}
  - {episode: 25, event: sensor_failed, robot: r5, sensor: camera}
  - {episode: 35, event: sensor_repaired, robot: r5, sensor: camera}
