// Placeholder: the lead writes the rooms unit tests here.
