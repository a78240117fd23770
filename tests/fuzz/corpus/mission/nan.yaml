legs:
  - inspect: {asset: x, standoff_m: .nan}
