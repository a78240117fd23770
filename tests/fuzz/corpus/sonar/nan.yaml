mount: {tilt_deg: 10, x_m: .nan}
