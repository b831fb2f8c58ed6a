image: ../good/two_rooms.pgm
resolution: 0.1
occupied_thresh: 0.3
free_thresh: 0.6
