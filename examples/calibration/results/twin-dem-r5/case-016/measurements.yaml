source: physical
description: "twin case-016 of seed 8111: measurements with noise (sd = 0.08 x the spread over the box), each the mean of 5 repeats"
records:
  - experiment: repose-funnel
    conditions: {outlet_height: 0.03, particles: 500}
    observables:
      repose_angle: {value: 22.13646881562742, sd: 1.1825443747246864, n: 5, unit: deg}
      pile_height: {value: 0.01194828250065368, sd: 0.00039172215918939235, n: 5, unit: m}
      pile_toe_radius: {value: 0.03748344729454319, sd: 0.00040773037966283527, n: 5, unit: m}
  - experiment: repose-funnel
    conditions: {outlet_height: 0.04, particles: 1000}
    observables:
      repose_angle: {value: 28.84815230654449, sd: 0.9885263756403119, n: 5, unit: deg}
      pile_height: {value: 0.01754122770120712, sd: 0.000480000000000001, n: 5, unit: m}
      pile_toe_radius: {value: 0.04312204238611325, sd: 0.000476420245161766, n: 5, unit: m}
      bulk_density: {value: 1442.1033899789606, sd: 4.143858223907944, n: 5, unit: kg/m^3}
  - experiment: rod-drop
    conditions: {drop_height: 0.05}
    observables:
      insertion_depth: {value: 0.007790294210881429, sd: 0.00021698031088207198, n: 5, unit: m}
      peak_deceleration: {value: 216.94714225226602, sd: 3.9043795551761566, n: 5, unit: m/s^2}
  - experiment: rod-drop
    conditions: {drop_height: 0.15}
    observables:
      insertion_depth: {value: 0.014535023608405463, sd: 0.0002514735838285978, n: 5, unit: m}
      peak_deceleration: {value: 403.54961235849925, sd: 6.657811608014738, n: 5, unit: m/s^2}
  - experiment: slope-friction
    conditions: {}
    observables:
      sliding_angle: {value: 16.817485654590843, sd: 0.26734865225566223, n: 5, unit: deg}
