source: physical
description: "twin case-008 of seed 8111: measurements with noise (sd = 0.08 x the spread over the box), each the mean of 5 repeats"
records:
  - experiment: repose-funnel
    conditions: {outlet_height: 0.03, particles: 500}
    observables:
      repose_angle: {value: 50.896338509461984, sd: 1.1825443747246864, n: 5, unit: deg}
      pile_height: {value: 0.020947587242316407, sd: 0.00039172215918939235, n: 5, unit: m}
      pile_toe_radius: {value: 0.025623500840780467, sd: 0.00040773037966283527, n: 5, unit: m}
      bulk_density: {value: 1313.9946999183217, sd: 4.5731482733867, n: 5, unit: kg/m^3}
  - experiment: repose-funnel
    conditions: {outlet_height: 0.04, particles: 1000}
    observables:
      repose_angle: {value: 54.843930455474876, sd: 0.9885263756403119, n: 5, unit: deg}
      pile_height: {value: 0.029201001941269157, sd: 0.000480000000000001, n: 5, unit: m}
      pile_toe_radius: {value: 0.028058107298201358, sd: 0.000476420245161766, n: 5, unit: m}
      bulk_density: {value: 1336.9109280634766, sd: 4.143858223907944, n: 5, unit: kg/m^3}
  - experiment: rod-drop
    conditions: {drop_height: 0.05}
    observables:
      insertion_depth: {value: 0.009102985092530583, sd: 0.00021698031088207198, n: 5, unit: m}
      peak_deceleration: {value: 135.14173510364373, sd: 3.9043795551761566, n: 5, unit: m/s^2}
  - experiment: rod-drop
    conditions: {drop_height: 0.15}
    observables:
      insertion_depth: {value: 0.014889658081631087, sd: 0.0002514735838285978, n: 5, unit: m}
      peak_deceleration: {value: 324.0198459197048, sd: 6.657811608014738, n: 5, unit: m/s^2}
  - experiment: slope-friction
    conditions: {}
    observables:
      sliding_angle: {value: 15.525561723532046, sd: 0.26734865225566223, n: 5, unit: deg}
