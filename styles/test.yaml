# test: golden images (tests/golden). No text layers (fonts differ between machines), fixed size, every
# geometry layer, so a change in any stage result or in the renderer shows up as a pixel difference.
extends: paper
size: [640, 400]
dpi: 96
crop: false          # goldens keep the whole image (office_areas_crop crops on its own)
layers: [map, voronoi, topology, boundary, alpha-rooms, areas-unmerged, areas, passages, passage-graph, paths]
ids: false
areas:
  fill_opacity: 0.6
