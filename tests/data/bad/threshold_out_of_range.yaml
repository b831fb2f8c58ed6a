image: ../good/two_rooms.pgm
resolution: 0.1
occupied_thresh: 1.5
