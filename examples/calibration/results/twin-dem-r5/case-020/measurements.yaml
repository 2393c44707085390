source: physical
description: "twin case-020 of seed 8111: measurements with noise (sd = 0.08 x the spread over the box), each the mean of 5 repeats"
records:
  - experiment: repose-funnel
    conditions: {outlet_height: 0.03, particles: 500}
    observables:
      repose_angle: {value: 32.237975543398285, sd: 1.1825443747246864, n: 5, unit: deg}
      pile_height: {value: 0.016648607378992337, sd: 0.00039172215918939235, n: 5, unit: m}
      pile_toe_radius: {value: 0.026298671217415796, sd: 0.00040773037966283527, n: 5, unit: m}
      bulk_density: {value: 1368.0640208498824, sd: 4.5731482733867, n: 5, unit: kg/m^3}
  - experiment: repose-funnel
    conditions: {outlet_height: 0.04, particles: 1000}
    observables:
      repose_angle: {value: 39.88801675653031, sd: 0.9885263756403119, n: 5, unit: deg}
      pile_height: {value: 0.02192031567348726, sd: 0.000480000000000001, n: 5, unit: m}
      pile_toe_radius: {value: 0.03016462826495232, sd: 0.000476420245161766, n: 5, unit: m}
      bulk_density: {value: 1392.1170317182164, sd: 4.143858223907944, n: 5, unit: kg/m^3}
  - experiment: rod-drop
    conditions: {drop_height: 0.05}
    observables:
      insertion_depth: {value: 0.012069057888780885, sd: 0.00021698031088207198, n: 5, unit: m}
      peak_deceleration: {value: 138.37777205000089, sd: 3.9043795551761566, n: 5, unit: m/s^2}
  - experiment: rod-drop
    conditions: {drop_height: 0.15}
    observables:
      insertion_depth: {value: 0.016742645329517258, sd: 0.0002514735838285978, n: 5, unit: m}
      peak_deceleration: {value: 344.9266401859977, sd: 6.657811608014738, n: 5, unit: m/s^2}
  - experiment: slope-friction
    conditions: {}
    observables:
      sliding_angle: {value: 21.332313912478078, sd: 0.26734865225566223, n: 5, unit: deg}
