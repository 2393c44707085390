source: physical
description: "twin case-002 of seed 6007: measurements with noise (sd = 0.08 x the spread over the box)"
records:
  - experiment: repose-funnel
    conditions: {outlet_height: 0.03, particles: 500}
    observables:
      repose_angle: {value: 47.31707438284108, sd: 0.8583628447420186, n: 1, unit: deg}
      pile_height: {value: 0.019850522019042117, sd: 0.0002872738240773081, n: 1, unit: m}
      pile_toe_radius: {value: 0.028941260831398658, sd: 0.00035180116898611747, n: 1, unit: m}
      bulk_density: {value: 1381.3465381255319, sd: 6.902756767137389, n: 1, unit: kg/m^3}
  - experiment: repose-funnel
    conditions: {outlet_height: 0.04, particles: 1000}
    observables:
      repose_angle: {value: 55.748355626304445, sd: 0.9234092728189728, n: 1, unit: deg}
      pile_height: {value: 0.02768507029911046, sd: 0.00042739472387945783, n: 1, unit: m}
      pile_toe_radius: {value: 0.037129008191832014, sd: 0.0003654791375714917, n: 1, unit: m}
      bulk_density: {value: 1390.4998426011282, sd: 3.2592252400410127, n: 1, unit: kg/m^3}
  - experiment: rod-drop
    conditions: {drop_height: 0.05}
    observables:
      insertion_depth: {value: 0.002959760082989254, sd: 0.0002013089110275717, n: 1, unit: m}
      peak_deceleration: {value: 220.23269286157557, sd: 2.513058429554384, n: 1, unit: m/s^2}
  - experiment: rod-drop
    conditions: {drop_height: 0.15}
    observables:
      insertion_depth: {value: 0.009529386622908798, sd: 0.0002281610116187397, n: 1, unit: m}
      peak_deceleration: {value: 420.87276933869475, sd: 6.932255489711792, n: 1, unit: m/s^2}
  - experiment: slope-friction
    conditions: {}
    observables:
      sliding_angle: {value: 18.461499373798958, sd: 0.5606154146503649, n: 1, unit: deg}
