source: physical
description: "twin case-016 of seed 6007: measurements with noise (sd = 0.08 x the spread over the box)"
records:
  - experiment: repose-funnel
    conditions: {outlet_height: 0.03, particles: 500}
    observables:
      repose_angle: {value: 31.444411526079378, sd: 0.8583628447420186, n: 1, unit: deg}
      pile_height: {value: 0.016238794260017595, sd: 0.0002872738240773081, n: 1, unit: m}
      pile_toe_radius: {value: 0.027617651405482665, sd: 0.00035180116898611747, n: 1, unit: m}
      bulk_density: {value: 1398.7904958751164, sd: 6.902756767137389, n: 1, unit: kg/m^3}
  - experiment: repose-funnel
    conditions: {outlet_height: 0.04, particles: 1000}
    observables:
      repose_angle: {value: 35.835206453537495, sd: 0.9234092728189728, n: 1, unit: deg}
      pile_height: {value: 0.02005639777210858, sd: 0.00042739472387945783, n: 1, unit: m}
      pile_toe_radius: {value: 0.03353730952841823, sd: 0.0003654791375714917, n: 1, unit: m}
      bulk_density: {value: 1409.331068638862, sd: 3.2592252400410127, n: 1, unit: kg/m^3}
  - experiment: rod-drop
    conditions: {drop_height: 0.05}
    observables:
      insertion_depth: {value: 0.007513952908663574, sd: 0.0002013089110275717, n: 1, unit: m}
      peak_deceleration: {value: 175.62331767390612, sd: 2.513058429554384, n: 1, unit: m/s^2}
  - experiment: rod-drop
    conditions: {drop_height: 0.15}
    observables:
      insertion_depth: {value: 0.013827416060797378, sd: 0.0002281610116187397, n: 1, unit: m}
      peak_deceleration: {value: 346.2426023672524, sd: 6.932255489711792, n: 1, unit: m/s^2}
  - experiment: slope-friction
    conditions: {}
    observables:
      sliding_angle: {value: 43.6247755369366, sd: 0.5606154146503649, n: 1, unit: deg}
