voronoi:
  clearence_m: 0.2
