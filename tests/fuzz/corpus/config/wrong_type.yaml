voronoi:
  dead_end_rounds: many
