# every section may be given; values mirror ag::Params
voronoi:
  clearance_m: 0.2
rooms:
  door_width_m: 0.0
areas: {min_area_m2: 0.5}
