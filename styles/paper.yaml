# paper: print-ready figures. Vector output (figure.svg / figure.pdf) is the one to put in a paper.
# Areas use Paul Tol's colour-blind-safe "light" scheme without its pale grey (grey reads as "no area");
# lines use Okabe-Ito hues. Outside the mapped region a white veil lightens the occupied space.
scale: 1.0            # figure units (1/96 in) per map cell
dpi: 96               # PNG density; --dpi 300 for print rasters
size: [0, 0]          # [0, 0] = size from the map and scale
crop_margin_m: 1.0
background: "#ffffff"
font: {family: DejaVu Sans, size: 11}
layers: [map, areas, passages, paths, labels, legend, scalebar]
ids: false
palette: ["#77AADD", "#EE8866", "#EEDD88", "#FFAABB", "#99DDFF", "#44BB99", "#BBCC33", "#AAAA00"]
path_palette: ["#000000", "#0072B2", "#D55E00", "#009E73", "#CC79A7"]
map: {free: "#ffffff", occupied: "#333333", unknown: "#d4d4d4", outside: "#ffffffb8"}
voronoi: {color: "#9a9a9a", width: 0.6}
topology:
  junction: {color: "#0072B2", width: 1.6}
  dead_end: {color: "#D55E00", width: 1.2, dash: [3, 2]}
  vertex_radius: 2.2
  vertex_color: "#000000"
boundary: {color: "#000000", width: 1.4, dash: [6, 3]}
alpha_rooms:
  outline: {color: "#009E73", width: 1.4}
  fill: "#009E7333"
areas_unmerged:
  outline: {color: "#4d4d4d", width: 0.7, dash: [2, 2]}
  fill_opacity: 0.45
areas:
  outline: {color: "#4d4d4d", width: 0.6}
  fill_opacity: 0.9
passages:
  line: {color: "#CC3311", width: 2.4}
  casing: {color: "#ffffff", width: 4.4}
  end_radius: 0
passage_graph:
  edge: {color: "#332288", width: 1.2, dash: [4, 2]}   # dashed: never mistaken for a (solid) path
  vertex_radius: 3.0
  vertex_color: "#332288"
paths:
  line: {color: "#000000", width: 2.4}
  casing: {color: "#ffffff", width: 4.4}
  end_radius: 4.0
labels: {size: 11, bold: true, color: "#000000", halo: "#ffffffdd", halo_width: 2.5}
legend:
  text: {size: 10, color: "#000000"}
  box: "#ffffffe6"
  frame: {color: "#808080", width: 0.75}
  position: below      # a strip under the map: never hides map content
scalebar:
  line: {color: "#000000", width: 2.0}
  text: {size: 10, color: "#000000", halo: "#ffffffdd", halo_width: 2.5}
  fraction: 0.2
  position: below
id_text: {size: 8, color: "#333333", halo: "#ffffffcc", halo_width: 2.0}
