source: physical
description: "twin case-007 of seed 8111: measurements with noise (sd = 0.08 x the spread over the box), each the mean of 5 repeats"
records:
  - experiment: repose-funnel
    conditions: {outlet_height: 0.03, particles: 500}
    observables:
      repose_angle: {value: 26.171693747085367, sd: 1.1825443747246864, n: 5, unit: deg}
      pile_height: {value: 0.014859259290668891, sd: 0.00039172215918939235, n: 5, unit: m}
      pile_toe_radius: {value: 0.03156454736358612, sd: 0.00040773037966283527, n: 5, unit: m}
      bulk_density: {value: 1300.2364502271494, sd: 4.5731482733867, n: 5, unit: kg/m^3}
  - experiment: repose-funnel
    conditions: {outlet_height: 0.04, particles: 1000}
    observables:
      repose_angle: {value: 36.93182428204474, sd: 0.9885263756403119, n: 5, unit: deg}
      pile_height: {value: 0.02010773106676788, sd: 0.000480000000000001, n: 5, unit: m}
      pile_toe_radius: {value: 0.03818865483271762, sd: 0.000476420245161766, n: 5, unit: m}
      bulk_density: {value: 1417.3254824247028, sd: 4.143858223907944, n: 5, unit: kg/m^3}
  - experiment: rod-drop
    conditions: {drop_height: 0.05}
    observables:
      insertion_depth: {value: 0.007376895138583963, sd: 0.00021698031088207198, n: 5, unit: m}
      peak_deceleration: {value: 164.74107693975566, sd: 3.9043795551761566, n: 5, unit: m/s^2}
  - experiment: rod-drop
    conditions: {drop_height: 0.15}
    observables:
      insertion_depth: {value: 0.013623477928151929, sd: 0.0002514735838285978, n: 5, unit: m}
      peak_deceleration: {value: 303.63481994791545, sd: 6.657811608014738, n: 5, unit: m/s^2}
  - experiment: slope-friction
    conditions: {}
    observables:
      sliding_angle: {value: 23.397251161326444, sd: 0.26734865225566223, n: 5, unit: deg}
