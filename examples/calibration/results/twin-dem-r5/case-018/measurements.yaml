source: physical
description: "twin case-018 of seed 8111: measurements with noise (sd = 0.08 x the spread over the box), each the mean of 5 repeats"
records:
  - experiment: repose-funnel
    conditions: {outlet_height: 0.03, particles: 500}
    observables:
      repose_angle: {value: 44.88726036984654, sd: 1.1825443747246864, n: 5, unit: deg}
      pile_height: {value: 0.02028215428444467, sd: 0.00039172215918939235, n: 5, unit: m}
      pile_toe_radius: {value: 0.0270159086445781, sd: 0.00040773037966283527, n: 5, unit: m}
      bulk_density: {value: 1331.1766457246936, sd: 4.5731482733867, n: 5, unit: kg/m^3}
  - experiment: repose-funnel
    conditions: {outlet_height: 0.04, particles: 1000}
    observables:
      repose_angle: {value: 54.57109394424917, sd: 0.9885263756403119, n: 5, unit: deg}
      pile_height: {value: 0.028705789203221303, sd: 0.000480000000000001, n: 5, unit: m}
      pile_toe_radius: {value: 0.03135758691050091, sd: 0.000476420245161766, n: 5, unit: m}
      bulk_density: {value: 1347.847260416763, sd: 4.143858223907944, n: 5, unit: kg/m^3}
  - experiment: rod-drop
    conditions: {drop_height: 0.05}
    observables:
      insertion_depth: {value: 0.0067779328677039005, sd: 0.00021698031088207198, n: 5, unit: m}
      peak_deceleration: {value: 193.36421398478734, sd: 3.9043795551761566, n: 5, unit: m/s^2}
  - experiment: rod-drop
    conditions: {drop_height: 0.15}
    observables:
      insertion_depth: {value: 0.013066615801035079, sd: 0.0002514735838285978, n: 5, unit: m}
      peak_deceleration: {value: 370.04939945825, sd: 6.657811608014738, n: 5, unit: m/s^2}
  - experiment: slope-friction
    conditions: {}
    observables:
      sliding_angle: {value: 21.401040590021218, sd: 0.26734865225566223, n: 5, unit: deg}
