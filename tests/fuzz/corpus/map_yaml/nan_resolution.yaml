image: map.pgm
resolution: .nan
origin: [0, 0, 0]
