# Dataset for the default plant (scenes/plant.yaml): a detector (YOLO OBB) and a place-region
# classifier (YOLO classify) trained on the same images, as in the paper (Sec. III-C, III-D).
#   build/flsim dataset --config scenes/dataset_plant.yaml --out out/dataset --previews 12
# Paths are relative to this file. Every key is optional except `scene`; the values below are
# the defaults unless marked.
scene: plant.yaml
# sonar: gemini720i.yaml          # default: Tritech Gemini 720i (flsim's built-in defaults)
assets: [manifold, wellhead, protection_cover, plet]   # grids around these (default: all)
seed: 1

grid:
  spacing_m: 2.0                  # square grid in the asset frame
  min_distance_m: 4.0             # annulus around the asset origin (horizontal distance)
  max_distance_m: 18.0            # default 0.9 * max range (18 m for the Gemini's 20 m)
  altitudes_m: [2.5, 4.0]         # above the local seabed
  view_offsets_deg: [0, -15, 15]  # facing the asset origin, then turned by each offset
  vehicle_radius_m: 1.0           # poses whose sphere comes this close to a mesh or the seabed are discarded

jitter:                           # uniform half widths; 0 = off (default)
  position_m: 0.25
  yaw_deg: 3
  altitude_m: 0.2
  tilt_deg: 2

none:                             # images that see no asset
  ratio: 0.1                      # per split, relative to its object poses (or train/val/test counts)

splits: {train: 0.8, val: 0.1, test: 0.1}

labels:
  obb_source: pose                # pose (projectObb, what the particle filter predicts) or pixels
  min_visible_pixels: 30          # echo pixels for an asset to be labelled
  min_visible_fraction: 0.3       # box area left after clipping to the fan, else dropped
  keep_empty_views: false         # grid views that see no asset are dropped, not kept as `none`

output:
  previews: 0                     # --previews N
  dota: false                     # --dota
  png_level: 1                    # zlib level 1 with Z_RLE: ~1.1 ms per image (docs/dataset.md)
  png_rle: true
