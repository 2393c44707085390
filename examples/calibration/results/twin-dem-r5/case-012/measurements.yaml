source: physical
description: "twin case-012 of seed 8111: measurements with noise (sd = 0.08 x the spread over the box), each the mean of 5 repeats"
records:
  - experiment: repose-funnel
    conditions: {outlet_height: 0.03, particles: 500}
    observables:
      repose_angle: {value: 64.73550285276163, sd: 1.1825443747246864, n: 5, unit: deg}
      pile_height: {value: 0.02598484869971047, sd: 0.00039172215918939235, n: 5, unit: m}
      pile_toe_radius: {value: 0.021810813375671277, sd: 0.00040773037966283527, n: 5, unit: m}
      bulk_density: {value: 1321.2471501090342, sd: 4.5731482733867, n: 5, unit: kg/m^3}
  - experiment: repose-funnel
    conditions: {outlet_height: 0.04, particles: 1000}
    observables:
      repose_angle: {value: 67.68559080476517, sd: 0.9885263756403119, n: 5, unit: deg}
      pile_height: {value: 0.03734908799885371, sd: 0.000480000000000001, n: 5, unit: m}
      pile_toe_radius: {value: 0.025079597351665695, sd: 0.000476420245161766, n: 5, unit: m}
      bulk_density: {value: 1320.3069380330146, sd: 4.143858223907944, n: 5, unit: kg/m^3}
  - experiment: rod-drop
    conditions: {drop_height: 0.05}
    observables:
      insertion_depth: {value: 0.007805763955857732, sd: 0.00021698031088207198, n: 5, unit: m}
      peak_deceleration: {value: 139.70214524722743, sd: 3.9043795551761566, n: 5, unit: m/s^2}
  - experiment: rod-drop
    conditions: {drop_height: 0.15}
    observables:
      insertion_depth: {value: 0.016099966396374003, sd: 0.0002514735838285978, n: 5, unit: m}
      peak_deceleration: {value: 293.94850473447315, sd: 6.657811608014738, n: 5, unit: m/s^2}
  - experiment: slope-friction
    conditions: {}
    observables:
      sliding_angle: {value: 15.946030377399392, sd: 0.26734865225566223, n: 5, unit: deg}
