grasping:
  seeds: 30
motion:
  planner:
    basket_rim_V: [0, 0.5, 0.9]
