areas:
  split_corridors: sometimes
