source: physical
description: "twin case-006 of seed 8111: measurements with noise (sd = 0.08 x the spread over the box), each the mean of 5 repeats"
records:
  - experiment: repose-funnel
    conditions: {outlet_height: 0.03, particles: 500}
    observables:
      repose_angle: {value: 25.643497628729126, sd: 1.1825443747246864, n: 5, unit: deg}
      pile_height: {value: 0.01418638887768071, sd: 0.00039172215918939235, n: 5, unit: m}
      pile_toe_radius: {value: 0.03288022846310787, sd: 0.00040773037966283527, n: 5, unit: m}
      bulk_density: {value: 1282.0158191433775, sd: 4.5731482733867, n: 5, unit: kg/m^3}
  - experiment: repose-funnel
    conditions: {outlet_height: 0.04, particles: 1000}
    observables:
      repose_angle: {value: 35.676689811544286, sd: 0.9885263756403119, n: 5, unit: deg}
      pile_height: {value: 0.019671483756134804, sd: 0.000480000000000001, n: 5, unit: m}
      pile_toe_radius: {value: 0.03920376054771208, sd: 0.000476420245161766, n: 5, unit: m}
      bulk_density: {value: 1428.6532839196896, sd: 4.143858223907944, n: 5, unit: kg/m^3}
  - experiment: rod-drop
    conditions: {drop_height: 0.05}
    observables:
      insertion_depth: {value: 0.004884196174534708, sd: 0.00021698031088207198, n: 5, unit: m}
      peak_deceleration: {value: 282.74556664432976, sd: 3.9043795551761566, n: 5, unit: m/s^2}
  - experiment: rod-drop
    conditions: {drop_height: 0.15}
    observables:
      insertion_depth: {value: 0.009766608849007662, sd: 0.0002514735838285978, n: 5, unit: m}
      peak_deceleration: {value: 569.4404102725912, sd: 6.657811608014738, n: 5, unit: m/s^2}
  - experiment: slope-friction
    conditions: {}
    observables:
      sliding_angle: {value: 23.816259653914308, sd: 0.26734865225566223, n: 5, unit: deg}
