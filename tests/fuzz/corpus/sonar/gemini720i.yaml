# Tritech Gemini 720i as used in the paper (these are also flsim's built-in defaults).
max_range_m: 20
min_range_m: 0.2
horizontal_fov_deg: 120
vertical_aperture_deg: 20
num_beams: 512
elevation_rays: 64
subbeam_rays: 1
bearing_spacing: uniform
range_resolution_m: 0.0390625
frequency_hz: 720000
mount: {x_m: 0.5, y_m: 0, z_m: 0, tilt_deg: 10}
image: {width_px: 440, height_px: 512}
