source: physical
description: "twin case-011 of seed 6007: measurements with noise (sd = 0.08 x the spread over the box)"
records:
  - experiment: repose-funnel
    conditions: {outlet_height: 0.03, particles: 500}
    observables:
      repose_angle: {value: 29.530735594972455, sd: 0.8583628447420186, n: 1, unit: deg}
      pile_height: {value: 0.016227442598790807, sd: 0.0002872738240773081, n: 1, unit: m}
      pile_toe_radius: {value: 0.030936981695345356, sd: 0.00035180116898611747, n: 1, unit: m}
      bulk_density: {value: 1366.0251162205248, sd: 6.902756767137389, n: 1, unit: kg/m^3}
  - experiment: repose-funnel
    conditions: {outlet_height: 0.04, particles: 1000}
    observables:
      repose_angle: {value: 38.97038282204015, sd: 0.9234092728189728, n: 1, unit: deg}
      pile_height: {value: 0.021430898071143328, sd: 0.00042739472387945783, n: 1, unit: m}
      pile_toe_radius: {value: 0.043264802185596155, sd: 0.0003654791375714917, n: 1, unit: m}
      bulk_density: {value: 1385.9927347905077, sd: 3.2592252400410127, n: 1, unit: kg/m^3}
  - experiment: rod-drop
    conditions: {drop_height: 0.05}
    observables:
      insertion_depth: {value: 0.006460931272329672, sd: 0.0002013089110275717, n: 1, unit: m}
      peak_deceleration: {value: 197.8917470628454, sd: 2.513058429554384, n: 1, unit: m/s^2}
  - experiment: rod-drop
    conditions: {drop_height: 0.15}
    observables:
      insertion_depth: {value: 0.011835083957139638, sd: 0.0002281610116187397, n: 1, unit: m}
      peak_deceleration: {value: 379.91867825640117, sd: 6.932255489711792, n: 1, unit: m/s^2}
  - experiment: slope-friction
    conditions: {}
    observables:
      sliding_angle: {value: 26.170145599571928, sd: 0.5606154146503649, n: 1, unit: deg}
