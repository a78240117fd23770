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
# Image formation (README, "Model"): each stage's switch and parameters.
imaging:
  incidence: true              # echo x incidence term (Lambertian + the material's specular lobe)
  elevation_pattern: true      # the aperture's sinc^2 (-3 dB at its edge), on transmit and receive
  spreading_loss: true         # 1/R^2 and absorption
  tvg: true                    # time-varied gain: R^n and absorption undone
  tvg_spreading_exponent: 3
  footprint_spreading: true    # each ray's echo over its footprint's range extent
  max_footprint_m: 2
  max_asset_footprint_m: 0.25
  azimuth_leakage: true        # main lobe across neighbouring beams + side-lobe floor
  azimuth_beamwidth_deg: 1
  sidelobe_db: -32
  sidelobe_beams: 48
  speckle: exponential         # exponential | rayleigh | off
  speckle_mode: scatterer      # scatterer (stays put for a static scene) | frame (new every frame)
  speckle_cell_m: 0.04
  noise: true                  # additive receiver noise, before TVG
  noise_db: -72
  gain_db: -6                  # display: 8-bit value from 10 log10 I + gain_db over dynamic_range_db
  dynamic_range_db: 40
  gamma: 1
