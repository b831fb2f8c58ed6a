voronoi:
  clearance_m: {value: 0.2}
