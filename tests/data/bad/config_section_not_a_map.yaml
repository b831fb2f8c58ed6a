voronoi: 0.2
