# slides: dark background, thick lines, large text (readable from the back of a room).
extends: paper
scale: 1.5
background: "#1b1b1f"
font: {family: DejaVu Sans, size: 22}
palette: ["#56B4E9", "#E69F00", "#009E73", "#F0E442", "#CC79A7", "#0072B2", "#D55E00"]  # Okabe-Ito without grey/black
path_palette: ["#ffffff", "#F0E442", "#56B4E9", "#CC79A7"]
map: {free: "#3a3a42", occupied: "#a3a3ab", unknown: "#6b6b73", outside: "#1b1b1f"}  # light walls, mid-grey unknown, the outside is the background
voronoi: {color: "#8a8a8a", width: 1.2}
topology:
  junction: {color: "#56B4E9", width: 3.5}
  dead_end: {color: "#E69F00", width: 2.5, dash: [6, 4]}
  vertex_radius: 4.5
  vertex_color: "#ffffff"
boundary: {color: "#ffffff", width: 3.0, dash: [10, 5]}
alpha_rooms:
  outline: {color: "#009E73", width: 3.0}
  fill: "#009E7340"
areas_unmerged:
  outline: {color: "#d0d0d0", width: 1.5, dash: [4, 3]}
areas:
  outline: {color: "#1b1b1f", width: 1.5}
  fill_opacity: 0.8
passages:
  line: {color: "#ff5a36", width: 5.0}
  casing: {color: "#1b1b1f", width: 9.0}
passage_graph:
  edge: {color: "#ffffff", width: 2.5}
  vertex_radius: 6.0
  vertex_color: "#F0E442"
paths:
  line: {color: "#ffffff", width: 5.0}
  casing: {color: "#1b1b1f", width: 9.0}
  end_radius: 8.0
labels: {bold: true, color: "#ffffff", halo: "#1b1b1fdd", halo_width: 4.0}
legend:
  text: {color: "#ffffff"}
  box: "#1b1b1fe6"
  frame: {color: "#bbbbbb", width: 1.5}
scalebar:
  line: {color: "#ffffff", width: 4.0}
  text: {color: "#ffffff", halo: "#1b1b1fdd", halo_width: 4.0}
id_text: {size: 14, color: "#ffffff", halo: "#1b1b1fcc", halo_width: 3.0}
