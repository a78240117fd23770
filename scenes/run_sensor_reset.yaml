# Run config (flsim mission --config / flsim eval run:) with flsim's two filter additions beyond
# the paper (docs/pf.md): sensor resetting from the detections and the SAD outlier cap. Use it
# for localization from a wide prior; the defaults run the paper's filter as written.
mode: localization
pf:
  sensor_reset: {enabled: true}
  sad: {outlier_distance: 3}
