voronio:
  clearance_m: 0.2
