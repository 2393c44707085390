source: physical
description: "twin case-002 of seed 8111: measurements with noise (sd = 0.08 x the spread over the box), each the mean of 5 repeats"
records:
  - experiment: repose-funnel
    conditions: {outlet_height: 0.03, particles: 500}
    observables:
      repose_angle: {value: 45.95270599197059, sd: 1.1825443747246864, n: 5, unit: deg}
      pile_height: {value: 0.02031483976885002, sd: 0.00039172215918939235, n: 5, unit: m}
      pile_toe_radius: {value: 0.026260937200834843, sd: 0.00040773037966283527, n: 5, unit: m}
      bulk_density: {value: 1340.821422946127, sd: 4.5731482733867, n: 5, unit: kg/m^3}
  - experiment: repose-funnel
    conditions: {outlet_height: 0.04, particles: 1000}
    observables:
      repose_angle: {value: 53.79836064525102, sd: 0.9885263756403119, n: 5, unit: deg}
      pile_height: {value: 0.02750820267577339, sd: 0.000480000000000001, n: 5, unit: m}
      pile_toe_radius: {value: 0.030758466282884134, sd: 0.000476420245161766, n: 5, unit: m}
      bulk_density: {value: 1349.1232267361831, sd: 4.143858223907944, n: 5, unit: kg/m^3}
  - experiment: rod-drop
    conditions: {drop_height: 0.05}
    observables:
      insertion_depth: {value: 0.008153163305931504, sd: 0.00021698031088207198, n: 5, unit: m}
      peak_deceleration: {value: 159.49219848275268, sd: 3.9043795551761566, n: 5, unit: m/s^2}
  - experiment: rod-drop
    conditions: {drop_height: 0.15}
    observables:
      insertion_depth: {value: 0.014586769817436626, sd: 0.0002514735838285978, n: 5, unit: m}
      peak_deceleration: {value: 316.54536775030266, sd: 6.657811608014738, n: 5, unit: m/s^2}
  - experiment: slope-friction
    conditions: {}
    observables:
      sliding_angle: {value: 13.309172419889098, sd: 0.26734865225566223, n: 5, unit: deg}
