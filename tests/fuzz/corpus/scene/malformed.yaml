seabed: [1, 2
