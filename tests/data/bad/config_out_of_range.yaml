voronoi:
  clearance_m: -1
