assets:
  - {name: a, class: c, mesh: missing.obj, pose: {x: 1, y: 2, yaw_deg: 30}}
