source: physical
description: "twin case-003 of seed 8111: measurements with noise (sd = 0.08 x the spread over the box), each the mean of 5 repeats"
records:
  - experiment: repose-funnel
    conditions: {outlet_height: 0.03, particles: 500}
    observables:
      repose_angle: {value: 30.462895913959255, sd: 1.1825443747246864, n: 5, unit: deg}
      pile_height: {value: 0.014571124498364816, sd: 0.00039172215918939235, n: 5, unit: m}
      pile_toe_radius: {value: 0.02875980268862275, sd: 0.00040773037966283527, n: 5, unit: m}
      bulk_density: {value: 1303.428820488271, sd: 4.5731482733867, n: 5, unit: kg/m^3}
  - experiment: repose-funnel
    conditions: {outlet_height: 0.04, particles: 1000}
    observables:
      repose_angle: {value: 41.519107869434656, sd: 0.9885263756403119, n: 5, unit: deg}
      pile_height: {value: 0.01984539607137275, sd: 0.000480000000000001, n: 5, unit: m}
      pile_toe_radius: {value: 0.035272385083741184, sd: 0.000476420245161766, n: 5, unit: m}
      bulk_density: {value: 1416.9402674545163, sd: 4.143858223907944, n: 5, unit: kg/m^3}
  - experiment: rod-drop
    conditions: {drop_height: 0.05}
    observables:
      insertion_depth: {value: 0.005998558219482007, sd: 0.00021698031088207198, n: 5, unit: m}
      peak_deceleration: {value: 213.68074674720052, sd: 3.9043795551761566, n: 5, unit: m/s^2}
  - experiment: rod-drop
    conditions: {drop_height: 0.15}
    observables:
      insertion_depth: {value: 0.01294443675223764, sd: 0.0002514735838285978, n: 5, unit: m}
      peak_deceleration: {value: 405.6151101544897, sd: 6.657811608014738, n: 5, unit: m/s^2}
  - experiment: slope-friction
    conditions: {}
    observables:
      sliding_angle: {value: 20.07579387105038, sd: 0.26734865225566223, n: 5, unit: deg}
