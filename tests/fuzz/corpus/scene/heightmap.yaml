seabed: {depth_m: 30, heightmap: {file: none.png, resolution_m: 1, height_m: 2, origin_m: [0, 0]}}
