# Mission 2: inspect one far-away asset that is not strongly symmetric in the sonar image (the
# PLET of plant.yaml, about 100 m from the manifold), two laps, then return to the start.
scene: plant.yaml
start: {x: -36, y: 84, yaw_deg: 50}    # about 18 m south-west of the PLET
cruise_speed_mps: 0.5
ins_rate_hz: 20
sonar_rate_hz: 5
altitude_m: 3
limits: {max_speed_mps: 1.0, max_turn_rate_deg_s: 10, max_accel_mps2: 0.1, max_turn_accel_deg_s2: 5}
legs:
  - inspect: {asset: plet, standoff_m: 7, laps: 2, direction: ccw}
  - return
