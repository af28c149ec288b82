team:
  # team.yaml
  name: spec-example              # optional
  sensors:                        # every sensor a robot or schema names must be declared
    gps:    {cost: 2.0}           # cost: paid once per robot on which the sensor is active; default 0
    laser:  {cost: 3.0}
    camera: {cost: 2.0}
    comm:   {}
  info_types:                     # every type a schema names must be declared
    f1: {about: self,  doc: own global position}        # about: self (default) or other
    f2: {about: other, doc: another robot's global position}
    f3: {about: other, doc: another robot's relative position}
    f4: {about: self,  doc: goal position}
  schemas:
    - {name: ps1_gps,   kind: perceptual, sensors: [gps],    inputs: [],       output: f1, cost: 1.0, success: 0.99}
    - {name: ps1_laser, kind: perceptual, sensors: [laser],  inputs: [],       output: f1, cost: 1.5, success: 0.97}
    - {name: ps3,       kind: perceptual,                    inputs: [f1, f3], output: f2, cost: 1.0, success: 0.99}
    - {name: ps4,       kind: perceptual,                    inputs: [f2, f3], output: f1, cost: 1.0, success: 0.99}
    - {name: ps5,       kind: perceptual, sensors: [camera], inputs: [],       output: f3, cost: 1.0, success: 0.95}
    - {name: cs_own,    kind: communication, sensors: [comm], send: f1, receive: f2, cost: 0.5, success: 0.98}
    - {name: cs_other,  kind: communication, sensors: [comm], send: f2, receive: f1, cost: 0.5, success: 0.98}
  robots:
    - {id: r1, sensors: [comm]}
    - {id: r3, sensors: [gps, comm]}
    - {id: r5, sensors: [laser, camera, comm], type: "4"}   # type is optional
  limits:
    max_subteam: 3                # MSS, default 3
    max_help: 3                   # MTH, default 3
task:
  # task.yaml
  name: localize                  # optional
  requires: [f1]                  # non-empty; every robot must obtain each of these types
