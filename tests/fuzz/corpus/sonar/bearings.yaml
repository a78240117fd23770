bearings_deg: [-1, 0, 1]
num_beams: 3
horizontal_fov_deg: 10
