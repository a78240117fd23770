# Mission 1 (the paper's easiest case): inspect two nearby assets of plant.yaml, the manifold
# and the wellhead (about 20 m apart), then return to the start. Seeing a second asset resolves
# the front/back ambiguity a single symmetric view leaves. The goto legs route the vehicle round
# the manifold instead of over it.
scene: plant.yaml
start: {x: -14, y: -12, yaw_deg: 40}   # about 15 m south-west of the manifold
cruise_speed_mps: 0.5
ins_rate_hz: 20
sonar_rate_hz: 5
altitude_m: 3          # the sonar (10 deg tilt, 20 deg aperture) sees the assets from ~8 m
limits: {max_speed_mps: 1.0, max_turn_rate_deg_s: 10, max_accel_mps2: 0.1, max_turn_accel_deg_s2: 5}
legs:
  - inspect: {asset: manifold, standoff_m: 7, laps: 1, direction: ccw}
  - goto: {x: 10, y: -10}
  - inspect: {asset: wellhead, standoff_m: 7, laps: 1, direction: cw}
  - goto: {x: 10, y: -10}
  - return
