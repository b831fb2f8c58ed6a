// Placeholder: the lead writes the area_graph unit tests here.
