source: physical
description: "twin case-001 of seed 8111: measurements with noise (sd = 0.08 x the spread over the box), each the mean of 5 repeats"
records:
  - experiment: repose-funnel
    conditions: {outlet_height: 0.03, particles: 500}
    observables:
      repose_angle: {value: 38.27268265144946, sd: 1.1825443747246864, n: 5, unit: deg}
      pile_height: {value: 0.01688173346701017, sd: 0.00039172215918939235, n: 5, unit: m}
      pile_toe_radius: {value: 0.027794868554322782, sd: 0.00040773037966283527, n: 5, unit: m}
      bulk_density: {value: 1296.8215085558793, sd: 4.5731482733867, n: 5, unit: kg/m^3}
  - experiment: repose-funnel
    conditions: {outlet_height: 0.04, particles: 1000}
    observables:
      repose_angle: {value: 46.06249606227366, sd: 0.9885263756403119, n: 5, unit: deg}
      pile_height: {value: 0.023989944642359023, sd: 0.000480000000000001, n: 5, unit: m}
      pile_toe_radius: {value: 0.030484246264886068, sd: 0.000476420245161766, n: 5, unit: m}
      bulk_density: {value: 1372.876550381699, sd: 4.143858223907944, n: 5, unit: kg/m^3}
  - experiment: rod-drop
    conditions: {drop_height: 0.05}
    observables:
      insertion_depth: {value: 0.007820335686120304, sd: 0.00021698031088207198, n: 5, unit: m}
      peak_deceleration: {value: 167.20859542043775, sd: 3.9043795551761566, n: 5, unit: m/s^2}
  - experiment: rod-drop
    conditions: {drop_height: 0.15}
    observables:
      insertion_depth: {value: 0.013798311208881808, sd: 0.0002514735838285978, n: 5, unit: m}
      peak_deceleration: {value: 343.50940191557527, sd: 6.657811608014738, n: 5, unit: m/s^2}
  - experiment: slope-friction
    conditions: {}
    observables:
      sliding_angle: {value: 13.169996333236705, sd: 0.26734865225566223, n: 5, unit: deg}
