# debug: every layer, ids on everything (v = Topology Graph vertex, e = edge, R = alpha room, p = passage,
# n = Passage Graph vertex, plain numbers = areas). Translucent fills so lower layers stay visible.
extends: paper
layers: [map, voronoi, topology, boundary, alpha-rooms, areas-unmerged, areas, errors, passages, passage-graph, paths,
         labels, legend, scalebar]
ids: true
scale: 1.5
voronoi: {color: "#b0b0b0", width: 0.4}
areas_unmerged: {fill_opacity: 0.0}
areas:
  fill_opacity: 0.45
alpha_rooms:
  outline: {color: "#009E73", width: 1.0, dash: [4, 2]}
  fill: none
labels: {size: 12}
