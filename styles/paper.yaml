# paper: print-ready figures. Vector output (figure.svg / figure.pdf) is the one to put in a paper.
# Sizes (line widths, dashes, radii, fonts) are in points at the figure's final size: with --width 3.5in the
# labels are 8 pt, the legend 7.5 pt and no line is thinner than 0.45 pt. Without --width the figure is
# 1 unit (1/96 in) per map cell.
# Areas use Paul Tol's colour-blind-safe "light" scheme without its pale grey (grey reads as "no area"), chosen
# per area so that neighbours differ under deuteranopia, protanopia and tritanopia too (render_unit_tests);
# lines use Okabe-Ito hues, solid lines that share a figure all differ under the three simulations.
units: pt
scale: 1.0            # figure units (1/96 in) per map cell, unless --width / --height
dpi: 96               # PNG density; --dpi 300 for print rasters
size: [0, 0]          # [0, 0] = size from the map and scale (or --width / --height)
crop: true            # crop to the mapped region plus crop_margin_m (--no-crop: the whole image)
crop_margin_m: 1.0
background: "#ffffff"
font: {family: DejaVu Sans, size: 8}
layers: [map, areas, passages, paths, labels, legend, scalebar]
ids: false
palette: ["#77AADD", "#EE8866", "#EEDD88", "#FFAABB", "#99DDFF", "#44BB99", "#BBCC33", "#AAAA00"]
path_palette: ["#000000", "#E69F00", "#0072B2", "#56B4E9"]
# One colour per cell class (cell_classes.hpp, computed by the pipeline): occupied = walls and obstacles, unknown =
# unobserved cells in the building (walls drawn grey in an input image are unknown cells, as map_server reads
# them: a mid grey, so they read as walls), outside = everything beyond the building's walls (map.wall_band_m
# from its free space) reached from the map border, outside the mapped region or never observed (a courtyard).
map: {free: "#ffffff", occupied: "#333333", unknown: "#a3a3a3", outside: "#ebebeb"}
voronoi: {color: "#9a9a9a", width: 0.45}
topology:
  junction: {color: "#332288", width: 1.2}
  dead_end: {color: "#D55E00", width: 0.9, dash: [2.25, 1.5]}
  vertex_radius: 1.65
  vertex_color: "#000000"
boundary: {color: "#000000", width: 1.05, dash: [4.5, 2.25]}
alpha_rooms:
  outline: {color: "#009E73", width: 1.05, dash: [3, 1.5]}   # dashed: told from the grey Voronoi diagram
  fill: "#009E7333"
areas_unmerged:
  outline: {color: "#4d4d4d", width: 0.5, dash: [1.5, 1.5]}
  fill_opacity: 0.45
areas:
  outline: {color: "#4d4d4d", width: 0.45}
  fill_opacity: 0.9
errors:                # with --gt: where the segmentation is wrong, over the areas
  merged: "#EE7733d2"  # GT rooms merged into one area
  split: "#0077BBd2"   # GT rooms split over several areas
  outside: "#882255d2" # area cells in no GT room
  correct: "#ffffffaa" # a veil over rooms segmented right, so the errors stand out
  outline: {color: "#000000", width: 0.75}
passages:
  line: {color: "#CC3311", width: 1.8}
  casing: {color: "#ffffff", width: 3.3}
  end_radius: 0
passage_graph:
  edge: {color: "#882255", width: 0.9, dash: [3, 1.5]}   # dashed: never mistaken for a (solid) path
  vertex_radius: 2.25
  vertex_color: "#882255"
paths:
  line: {color: "#000000", width: 1.8}
  casing: {color: "#ffffff", width: 3.3}
  end_radius: 3.0
labels: {size: 8, bold: true, color: "#000000", halo: "#ffffffdd", halo_width: 1.9}
legend:
  text: {size: 7.5, color: "#000000"}
  box: "#ffffffe6"
  frame: {color: "#808080", width: 0.55}
  position: below      # a strip under the map: never hides map content
scalebar:
  line: {color: "#000000", width: 1.5}
  text: {size: 7.5, color: "#000000", halo: "#ffffffdd", halo_width: 1.9}
  fraction: 0.2
  position: below
id_text: {size: 6, color: "#333333", halo: "#ffffffcc", halo_width: 1.5}
