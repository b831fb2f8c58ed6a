image: [a.pgm, b.pgm]
resolution: 0.1
