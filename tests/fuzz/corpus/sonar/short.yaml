max_range_m: 40
horizontal_fov_deg: 90
num_beams: 256
imaging: {speckle: rayleigh, tvg: false}
