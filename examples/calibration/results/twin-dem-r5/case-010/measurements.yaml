source: physical
description: "twin case-010 of seed 8111: measurements with noise (sd = 0.08 x the spread over the box), each the mean of 5 repeats"
records:
  - experiment: repose-funnel
    conditions: {outlet_height: 0.03, particles: 500}
    observables:
      repose_angle: {value: 37.535836419155274, sd: 1.1825443747246864, n: 5, unit: deg}
      pile_height: {value: 0.01673743950768024, sd: 0.00039172215918939235, n: 5, unit: m}
      pile_toe_radius: {value: 0.027241075427879458, sd: 0.00040773037966283527, n: 5, unit: m}
      bulk_density: {value: 1319.6023541487607, sd: 4.5731482733867, n: 5, unit: kg/m^3}
  - experiment: repose-funnel
    conditions: {outlet_height: 0.04, particles: 1000}
    observables:
      repose_angle: {value: 41.508514583281084, sd: 0.9885263756403119, n: 5, unit: deg}
      pile_height: {value: 0.023477375585925497, sd: 0.000480000000000001, n: 5, unit: m}
      pile_toe_radius: {value: 0.03358834690918544, sd: 0.000476420245161766, n: 5, unit: m}
      bulk_density: {value: 1358.1651361370823, sd: 4.143858223907944, n: 5, unit: kg/m^3}
  - experiment: rod-drop
    conditions: {drop_height: 0.05}
    observables:
      insertion_depth: {value: 0.005675039698158852, sd: 0.00021698031088207198, n: 5, unit: m}
      peak_deceleration: {value: 227.41420240734288, sd: 3.9043795551761566, n: 5, unit: m/s^2}
  - experiment: rod-drop
    conditions: {drop_height: 0.15}
    observables:
      insertion_depth: {value: 0.010704200093686377, sd: 0.0002514735838285978, n: 5, unit: m}
      peak_deceleration: {value: 423.3919531716614, sd: 6.657811608014738, n: 5, unit: m/s^2}
  - experiment: slope-friction
    conditions: {}
    observables:
      sliding_angle: {value: 21.98790199087428, sd: 0.26734865225566223, n: 5, unit: deg}
