image: ../good/two_rooms.pgm
resolution: 0.1
mode: fancy
