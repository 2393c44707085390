source: physical
description: "twin case-014 of seed 8111: measurements with noise (sd = 0.08 x the spread over the box), each the mean of 5 repeats"
records:
  - experiment: repose-funnel
    conditions: {outlet_height: 0.03, particles: 500}
    observables:
      repose_angle: {value: 43.385108883634345, sd: 1.1825443747246864, n: 5, unit: deg}
      pile_height: {value: 0.020342010497115433, sd: 0.00039172215918939235, n: 5, unit: m}
      pile_toe_radius: {value: 0.024275870014482177, sd: 0.00040773037966283527, n: 5, unit: m}
      bulk_density: {value: 1349.7225217209511, sd: 4.5731482733867, n: 5, unit: kg/m^3}
  - experiment: repose-funnel
    conditions: {outlet_height: 0.04, particles: 1000}
    observables:
      repose_angle: {value: 48.785807004007374, sd: 0.9885263756403119, n: 5, unit: deg}
      pile_height: {value: 0.027018998576429965, sd: 0.000480000000000001, n: 5, unit: m}
      pile_toe_radius: {value: 0.028145182765338228, sd: 0.000476420245161766, n: 5, unit: m}
      bulk_density: {value: 1351.2123553362785, sd: 4.143858223907944, n: 5, unit: kg/m^3}
  - experiment: rod-drop
    conditions: {drop_height: 0.05}
    observables:
      insertion_depth: {value: 0.010353400043933092, sd: 0.00021698031088207198, n: 5, unit: m}
      peak_deceleration: {value: 154.5807368465289, sd: 3.9043795551761566, n: 5, unit: m/s^2}
  - experiment: rod-drop
    conditions: {drop_height: 0.15}
    observables:
      insertion_depth: {value: 0.016119217352869614, sd: 0.0002514735838285978, n: 5, unit: m}
      peak_deceleration: {value: 264.59115825243833, sd: 6.657811608014738, n: 5, unit: m/s^2}
  - experiment: slope-friction
    conditions: {}
    observables:
      sliding_angle: {value: 20.65158049565556, sd: 0.26734865225566223, n: 5, unit: deg}
