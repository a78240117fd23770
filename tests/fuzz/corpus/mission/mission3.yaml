# Mission 3 (the paper's hardest case): inspect one strongly symmetric asset, the protection
# cover of plant.yaml (nearly square, far from the others), two laps, then return. With the SAD
# observation alone the mirrored pose explains the images as well as the true one.
scene: plant.yaml
start: {x: 78, y: -52, yaw_deg: 45}    # about 20 m south-west of the protection cover
cruise_speed_mps: 0.5
ins_rate_hz: 20
sonar_rate_hz: 5
altitude_m: 3
limits: {max_speed_mps: 1.0, max_turn_rate_deg_s: 10, max_accel_mps2: 0.1, max_turn_accel_deg_s2: 5}
legs:
  - inspect: {asset: protection_cover, standoff_m: 7, laps: 2, direction: cw}
  - return
