source: physical
description: "twin case-008 of seed 6007: measurements with noise (sd = 0.08 x the spread over the box)"
records:
  - experiment: repose-funnel
    conditions: {outlet_height: 0.03, particles: 500}
    observables:
      repose_angle: {value: 31.791830893942354, sd: 0.8583628447420186, n: 1, unit: deg}
      pile_height: {value: 0.0154612675217727, sd: 0.0002872738240773081, n: 1, unit: m}
      pile_toe_radius: {value: 0.03146461920322719, sd: 0.00035180116898611747, n: 1, unit: m}
      bulk_density: {value: 1342.324111522884, sd: 6.902756767137389, n: 1, unit: kg/m^3}
  - experiment: repose-funnel
    conditions: {outlet_height: 0.04, particles: 1000}
    observables:
      repose_angle: {value: 37.04640895446663, sd: 0.9234092728189728, n: 1, unit: deg}
      pile_height: {value: 0.021930757584076522, sd: 0.00042739472387945783, n: 1, unit: m}
      pile_toe_radius: {value: 0.03737878498924587, sd: 0.0003654791375714917, n: 1, unit: m}
      bulk_density: {value: 1375.6096816348374, sd: 3.2592252400410127, n: 1, unit: kg/m^3}
  - experiment: rod-drop
    conditions: {drop_height: 0.05}
    observables:
      insertion_depth: {value: 0.009329969105591977, sd: 0.0002013089110275717, n: 1, unit: m}
      peak_deceleration: {value: 223.0913989064325, sd: 2.513058429554384, n: 1, unit: m/s^2}
  - experiment: rod-drop
    conditions: {drop_height: 0.15}
    observables:
      insertion_depth: {value: 0.014087840830466153, sd: 0.0002281610116187397, n: 1, unit: m}
      peak_deceleration: {value: 374.7728050709039, sd: 6.932255489711792, n: 1, unit: m/s^2}
  - experiment: slope-friction
    conditions: {}
    observables:
      sliding_angle: {value: 14.549009461312554, sd: 0.5606154146503649, n: 1, unit: deg}
