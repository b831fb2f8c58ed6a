map:
  default_resolution_m: 0.05
  occupied_thresh: 0.65
  free_thresh: 0.196
  unknown_is_obstacle: true
preprocess:
  speck_max_area_m2: 0.05
voronoi:
  clearance_m: 0.15
  dead_end_rounds: 3
rooms:
  door_width_m: 1.0
  corridor_width_m: 1.8
areas:
  min_area_m2: 0.5
  split_corridors: false
plan:
  robot_radius_m: 0.2
  shorten: true
