assets: [{name: a, mesh: m.obj, pose: [1, 2, 3, 4, 5, 6], scale: 2, footprint_m: [1, 2], up_axis: y}]
