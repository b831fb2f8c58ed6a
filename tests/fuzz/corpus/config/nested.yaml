rooms:
  door_width_m: {a: 1}
