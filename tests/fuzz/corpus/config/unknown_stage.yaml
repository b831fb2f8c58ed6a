render:
  dpi: 300
