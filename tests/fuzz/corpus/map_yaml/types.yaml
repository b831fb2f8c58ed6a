image: [map.pgm]
resolution: fast
origin: 3
