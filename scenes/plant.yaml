# The default scene: a small subsea production plant like the paper's test plant (Sec. IV):
# four assets, two about 20 m apart (manifold, wellhead) and two about 100 m away from them
# (protection cover, PLET). Seabed at 30 m: sand with gentle relief and ripples.
name: plant
seabed:
  depth_m: 30
  reflectivity: 0.30
  roughness: 0.12
  ripples: {wavelength_m: 1.1, direction_deg: 35, slope: 0.10}
  texture_seed: 7
water:
  sound_speed_mps: 1500
  temperature_c: 10
  salinity_ppt: 35
materials:
  steel: {reflectivity: 0.9, specular: 0.35, roughness: 0.25}
  coated_steel: {reflectivity: 0.7, specular: 0.25, roughness: 0.3}
  grp: {reflectivity: 0.55, specular: 0.15, roughness: 0.4}   # glass-reinforced plastic
assets:
  - name: manifold
    class: manifold
    mesh: ../assets/manifold.obj
    pose: {x: 0, y: 0, yaw_deg: 20}
    material: steel
  - name: wellhead
    class: wellhead
    mesh: ../assets/wellhead.obj
    pose: {x: 17, y: 10, yaw_deg: -35}
    material: coated_steel
  - name: protection_cover
    class: protection_cover
    mesh: ../assets/protection_cover.obj
    pose: {x: 92, y: -38, yaw_deg: 50}
    material: grp
  - name: plet
    class: plet
    mesh: ../assets/plet.obj
    pose: {x: -24, y: 98, yaw_deg: 75}
    material: steel
