source: physical
description: "twin case-011 of seed 8111: measurements with noise (sd = 0.08 x the spread over the box), each the mean of 5 repeats"
records:
  - experiment: repose-funnel
    conditions: {outlet_height: 0.03, particles: 500}
    observables:
      repose_angle: {value: 38.174785566154036, sd: 1.1825443747246864, n: 5, unit: deg}
      pile_height: {value: 0.01695189328280855, sd: 0.00039172215918939235, n: 5, unit: m}
      pile_toe_radius: {value: 0.02658917412533377, sd: 0.00040773037966283527, n: 5, unit: m}
      bulk_density: {value: 1343.693562477169, sd: 4.5731482733867, n: 5, unit: kg/m^3}
  - experiment: repose-funnel
    conditions: {outlet_height: 0.04, particles: 1000}
    observables:
      repose_angle: {value: 45.423141020189426, sd: 0.9885263756403119, n: 5, unit: deg}
      pile_height: {value: 0.02389302894472607, sd: 0.000480000000000001, n: 5, unit: m}
      pile_toe_radius: {value: 0.0304421280440283, sd: 0.000476420245161766, n: 5, unit: m}
      bulk_density: {value: 1382.9468032073098, sd: 4.143858223907944, n: 5, unit: kg/m^3}
  - experiment: rod-drop
    conditions: {drop_height: 0.05}
    observables:
      insertion_depth: {value: 0.011331846554976868, sd: 0.00021698031088207198, n: 5, unit: m}
      peak_deceleration: {value: 180.89830872200133, sd: 3.9043795551761566, n: 5, unit: m/s^2}
  - experiment: rod-drop
    conditions: {drop_height: 0.15}
    observables:
      insertion_depth: {value: 0.01819539248552012, sd: 0.0002514735838285978, n: 5, unit: m}
      peak_deceleration: {value: 320.29930251576644, sd: 6.657811608014738, n: 5, unit: m/s^2}
  - experiment: slope-friction
    conditions: {}
    observables:
      sliding_angle: {value: 18.123621220176243, sd: 0.26734865225566223, n: 5, unit: deg}
