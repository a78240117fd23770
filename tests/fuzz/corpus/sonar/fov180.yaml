horizontal_fov_deg: 180
