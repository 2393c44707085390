source: physical
description: "twin case-009 of seed 8111: measurements with noise (sd = 0.08 x the spread over the box), each the mean of 5 repeats"
records:
  - experiment: repose-funnel
    conditions: {outlet_height: 0.03, particles: 500}
    observables:
      repose_angle: {value: 39.43275674738594, sd: 1.1825443747246864, n: 5, unit: deg}
      pile_height: {value: 0.016008427908398945, sd: 0.00039172215918939235, n: 5, unit: m}
      pile_toe_radius: {value: 0.029561537389652764, sd: 0.00040773037966283527, n: 5, unit: m}
      bulk_density: {value: 1326.0817730065387, sd: 4.5731482733867, n: 5, unit: kg/m^3}
  - experiment: repose-funnel
    conditions: {outlet_height: 0.04, particles: 1000}
    observables:
      repose_angle: {value: 48.503875835203395, sd: 0.9885263756403119, n: 5, unit: deg}
      pile_height: {value: 0.025041012083746688, sd: 0.000480000000000001, n: 5, unit: m}
      pile_toe_radius: {value: 0.03336070576225364, sd: 0.000476420245161766, n: 5, unit: m}
      bulk_density: {value: 1378.0357780948248, sd: 4.143858223907944, n: 5, unit: kg/m^3}
  - experiment: rod-drop
    conditions: {drop_height: 0.05}
    observables:
      insertion_depth: {value: 0.008790110856875234, sd: 0.00021698031088207198, n: 5, unit: m}
      peak_deceleration: {value: 174.19875931571826, sd: 3.9043795551761566, n: 5, unit: m/s^2}
  - experiment: rod-drop
    conditions: {drop_height: 0.15}
    observables:
      insertion_depth: {value: 0.015429576629596205, sd: 0.0002514735838285978, n: 5, unit: m}
      peak_deceleration: {value: 325.6991254592832, sd: 6.657811608014738, n: 5, unit: m/s^2}
  - experiment: slope-friction
    conditions: {}
    observables:
      sliding_angle: {value: 14.878517061608608, sd: 0.26734865225566223, n: 5, unit: deg}
