source: physical
description: "twin case-006 of seed 6007: measurements with noise (sd = 0.08 x the spread over the box)"
records:
  - experiment: repose-funnel
    conditions: {outlet_height: 0.03, particles: 500}
    observables:
      repose_angle: {value: 21.112748634283598, sd: 0.8583628447420186, n: 1, unit: deg}
      pile_height: {value: 0.013109225401403857, sd: 0.0002872738240773081, n: 1, unit: m}
      pile_toe_radius: {value: 0.028024005545288035, sd: 0.00035180116898611747, n: 1, unit: m}
      bulk_density: {value: 1080.5884508113347, sd: 6.902756767137389, n: 1, unit: kg/m^3}
  - experiment: repose-funnel
    conditions: {outlet_height: 0.04, particles: 1000}
    observables:
      repose_angle: {value: 32.76753593976402, sd: 0.9234092728189728, n: 1, unit: deg}
      pile_height: {value: 0.018546546110825426, sd: 0.00042739472387945783, n: 1, unit: m}
      pile_toe_radius: {value: 0.03203510525118442, sd: 0.0003654791375714917, n: 1, unit: m}
      bulk_density: {value: 1431.0502316753034, sd: 3.2592252400410127, n: 1, unit: kg/m^3}
  - experiment: rod-drop
    conditions: {drop_height: 0.05}
    observables:
      insertion_depth: {value: 0.00813627963386548, sd: 0.0002013089110275717, n: 1, unit: m}
      peak_deceleration: {value: 152.04023679881826, sd: 2.513058429554384, n: 1, unit: m/s^2}
  - experiment: rod-drop
    conditions: {drop_height: 0.15}
    observables:
      insertion_depth: {value: 0.01143881194216157, sd: 0.0002281610116187397, n: 1, unit: m}
      peak_deceleration: {value: 353.4069867427882, sd: 6.932255489711792, n: 1, unit: m/s^2}
  - experiment: slope-friction
    conditions: {}
    observables:
      sliding_angle: {value: 13.074212913841276, sd: 0.5606154146503649, n: 1, unit: deg}
