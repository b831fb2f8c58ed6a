// Placeholder: the lead writes the voronoi unit tests here.
