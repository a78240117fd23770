scene: plant.yaml
start: {x: 0, y: 0, yaw_deg: 0}
cruise_speed_mps: -1
legs: [return]
