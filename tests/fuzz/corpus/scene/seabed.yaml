seabed: {depth_m: 30, reflectivity: 0.3, roughness: 0.1, ripples: {wavelength_m: 1, direction_deg: 20, slope: 0.1}}
water: {temperature_c: 10, salinity_ppt: 35}
materials: {steel: 0.9, grp: {reflectivity: 0.5, specular: 0.1, roughness: 0.3}}
