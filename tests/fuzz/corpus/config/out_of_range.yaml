rooms:
  neck_ratio: 1.5
