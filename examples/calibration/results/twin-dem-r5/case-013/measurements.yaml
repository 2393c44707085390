source: physical
description: "twin case-013 of seed 8111: measurements with noise (sd = 0.08 x the spread over the box), each the mean of 5 repeats"
records:
  - experiment: repose-funnel
    conditions: {outlet_height: 0.03, particles: 500}
    observables:
      repose_angle: {value: 22.251452922627884, sd: 1.1825443747246864, n: 5, unit: deg}
      pile_height: {value: 0.012435209273354463, sd: 0.00039172215918939235, n: 5, unit: m}
      pile_toe_radius: {value: 0.03139577459780589, sd: 0.00040773037966283527, n: 5, unit: m}
  - experiment: repose-funnel
    conditions: {outlet_height: 0.04, particles: 1000}
    observables:
      repose_angle: {value: 31.620291040332965, sd: 0.9885263756403119, n: 5, unit: deg}
      pile_height: {value: 0.01915381624541666, sd: 0.000480000000000001, n: 5, unit: m}
      pile_toe_radius: {value: 0.03811175722041339, sd: 0.000476420245161766, n: 5, unit: m}
      bulk_density: {value: 1404.0815865207828, sd: 4.143858223907944, n: 5, unit: kg/m^3}
  - experiment: rod-drop
    conditions: {drop_height: 0.05}
    observables:
      insertion_depth: {value: 0.00839908901146774, sd: 0.00021698031088207198, n: 5, unit: m}
      peak_deceleration: {value: 218.45066221931785, sd: 3.9043795551761566, n: 5, unit: m/s^2}
  - experiment: rod-drop
    conditions: {drop_height: 0.15}
    observables:
      insertion_depth: {value: 0.014062115463412983, sd: 0.0002514735838285978, n: 5, unit: m}
      peak_deceleration: {value: 445.9664506271649, sd: 6.657811608014738, n: 5, unit: m/s^2}
  - experiment: slope-friction
    conditions: {}
    observables:
      sliding_angle: {value: 18.44352691065786, sd: 0.26734865225566223, n: 5, unit: deg}
