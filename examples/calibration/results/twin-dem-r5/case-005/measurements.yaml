source: physical
description: "twin case-005 of seed 8111: measurements with noise (sd = 0.08 x the spread over the box), each the mean of 5 repeats"
records:
  - experiment: repose-funnel
    conditions: {outlet_height: 0.03, particles: 500}
    observables:
      repose_angle: {value: 40.39617632635109, sd: 1.1825443747246864, n: 5, unit: deg}
      pile_height: {value: 0.019655533195186328, sd: 0.00039172215918939235, n: 5, unit: m}
      pile_toe_radius: {value: 0.026344405637199714, sd: 0.00040773037966283527, n: 5, unit: m}
      bulk_density: {value: 1344.4767423332637, sd: 4.5731482733867, n: 5, unit: kg/m^3}
  - experiment: repose-funnel
    conditions: {outlet_height: 0.04, particles: 1000}
    observables:
      repose_angle: {value: 50.47794405750095, sd: 0.9885263756403119, n: 5, unit: deg}
      pile_height: {value: 0.026996241525762705, sd: 0.000480000000000001, n: 5, unit: m}
      pile_toe_radius: {value: 0.03016629798770215, sd: 0.000476420245161766, n: 5, unit: m}
      bulk_density: {value: 1359.5913978777157, sd: 4.143858223907944, n: 5, unit: kg/m^3}
  - experiment: rod-drop
    conditions: {drop_height: 0.05}
    observables:
      insertion_depth: {value: 0.007740195642521338, sd: 0.00021698031088207198, n: 5, unit: m}
      peak_deceleration: {value: 195.8994066881663, sd: 3.9043795551761566, n: 5, unit: m/s^2}
  - experiment: rod-drop
    conditions: {drop_height: 0.15}
    observables:
      insertion_depth: {value: 0.01267510150042285, sd: 0.0002514735838285978, n: 5, unit: m}
      peak_deceleration: {value: 353.83895066658016, sd: 6.657811608014738, n: 5, unit: m/s^2}
  - experiment: slope-friction
    conditions: {}
    observables:
      sliding_angle: {value: 15.492208495339057, sd: 0.26734865225566223, n: 5, unit: deg}
