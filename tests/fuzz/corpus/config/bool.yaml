areas:
  split_corridors: yes
