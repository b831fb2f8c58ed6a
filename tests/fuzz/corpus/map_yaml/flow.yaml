{image: map.pgm, resolution: 0.05, origin: [0.5, 0.5, 1.57], occupied_thresh: 0.9, free_thresh: 0.1}
