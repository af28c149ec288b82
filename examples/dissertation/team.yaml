# The dissertation's illustrative example (Tang 2008, section 3.3): Table 3.1 (five robots,
# their sensors and robot types 6, 5, 4) and Table 3.2 (the schemas' inputs and outputs).
# The dissertation gives no costs; these are the spec's (docs/model.md, section 2).
# ps1 exists once per sensor that can provide it (GPS, laser); cs once per direction.
name: dissertation-example
sensors:
  gps:    {cost: 2.0}
  laser:  {cost: 3.0}
  camera: {cost: 2.0}
  comm:   {}
info_types:
  f1: {about: self,  doc: self global position}
  f2: {about: other, doc: another robot's global position}
  f3: {about: other, doc: another robot's relative position}
  f4: {about: self,  doc: goal position}
  f5: {about: self,  doc: motor control}
schemas:
  - {name: ps1_gps,   kind: perceptual, sensors: [gps],    inputs: [],       output: f1, cost: 1.0, success: 0.99}
  - {name: ps1_laser, kind: perceptual, sensors: [laser],  inputs: [],       output: f1, cost: 1.5, success: 0.97}
  - {name: ps2,       kind: perceptual,                    inputs: [],       output: f4, cost: 0.5, success: 1.0}
  - {name: ps3,       kind: perceptual,                    inputs: [f1, f3], output: f2, cost: 1.0, success: 0.99}
  - {name: ps4,       kind: perceptual,                    inputs: [f2, f3], output: f1, cost: 1.0, success: 0.99}
  - {name: ps5,       kind: perceptual, sensors: [camera], inputs: [],       output: f3, cost: 1.0, success: 0.95}
  - {name: ms,        kind: motor,                         inputs: [f1, f4], output: f5, cost: 0.5, success: 0.99}
  - {name: cs_own,    kind: communication, sensors: [comm], send: f1, receive: f2, cost: 0.5, success: 0.98}
  - {name: cs_other,  kind: communication, sensors: [comm], send: f2, receive: f1, cost: 0.5, success: 0.98}
robots:
  - {id: r1, sensors: [comm],                type: "6"}
  - {id: r2, sensors: [comm],                type: "6"}
  - {id: r3, sensors: [gps, comm],           type: "5"}
  - {id: r4, sensors: [gps, comm],           type: "5"}
  - {id: r5, sensors: [laser, camera, comm], type: "4"}
limits:
  max_subteam: 3
  max_help: 3
