source: physical
description: "twin case-004 of seed 8111: measurements with noise (sd = 0.08 x the spread over the box), each the mean of 5 repeats"
records:
  - experiment: repose-funnel
    conditions: {outlet_height: 0.03, particles: 500}
    observables:
      repose_angle: {value: 30.92204542070258, sd: 1.1825443747246864, n: 5, unit: deg}
      pile_height: {value: 0.015850037213508732, sd: 0.00039172215918939235, n: 5, unit: m}
      pile_toe_radius: {value: 0.02698856447849881, sd: 0.00040773037966283527, n: 5, unit: m}
      bulk_density: {value: 1369.0939326128835, sd: 4.5731482733867, n: 5, unit: kg/m^3}
  - experiment: repose-funnel
    conditions: {outlet_height: 0.04, particles: 1000}
    observables:
      repose_angle: {value: 38.566686598613984, sd: 0.9885263756403119, n: 5, unit: deg}
      pile_height: {value: 0.020767983491726028, sd: 0.000480000000000001, n: 5, unit: m}
      pile_toe_radius: {value: 0.03221545184566997, sd: 0.000476420245161766, n: 5, unit: m}
      bulk_density: {value: 1407.35810555876, sd: 4.143858223907944, n: 5, unit: kg/m^3}
  - experiment: rod-drop
    conditions: {drop_height: 0.05}
    observables:
      insertion_depth: {value: 0.009811459031334086, sd: 0.00021698031088207198, n: 5, unit: m}
      peak_deceleration: {value: 174.4422053283986, sd: 3.9043795551761566, n: 5, unit: m/s^2}
  - experiment: rod-drop
    conditions: {drop_height: 0.15}
    observables:
      insertion_depth: {value: 0.01395919285393033, sd: 0.0002514735838285978, n: 5, unit: m}
      peak_deceleration: {value: 333.09132534865705, sd: 6.657811608014738, n: 5, unit: m/s^2}
  - experiment: slope-friction
    conditions: {}
    observables:
      sliding_angle: {value: 22.193815958076968, sd: 0.26734865225566223, n: 5, unit: deg}
