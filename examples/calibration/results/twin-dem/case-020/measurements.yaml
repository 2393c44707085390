source: physical
description: "twin case-020 of seed 6007: measurements with noise (sd = 0.08 x the spread over the box)"
records:
  - experiment: repose-funnel
    conditions: {outlet_height: 0.03, particles: 500}
    observables:
      repose_angle: {value: 20.336186186496356, sd: 0.8583628447420186, n: 1, unit: deg}
      pile_height: {value: 0.011738273679772657, sd: 0.0002872738240773081, n: 1, unit: m}
      pile_toe_radius: {value: 0.0400545073431386, sd: 0.00035180116898611747, n: 1, unit: m}
  - experiment: repose-funnel
    conditions: {outlet_height: 0.04, particles: 1000}
    observables:
      repose_angle: {value: 27.953764456144903, sd: 0.9234092728189728, n: 1, unit: deg}
      pile_height: {value: 0.018150285045792306, sd: 0.00042739472387945783, n: 1, unit: m}
      pile_toe_radius: {value: 0.04304718567814165, sd: 0.0003654791375714917, n: 1, unit: m}
      bulk_density: {value: 1455.5973163108995, sd: 3.2592252400410127, n: 1, unit: kg/m^3}
  - experiment: rod-drop
    conditions: {drop_height: 0.05}
    observables:
      insertion_depth: {value: 0.007187059414263281, sd: 0.0002013089110275717, n: 1, unit: m}
      peak_deceleration: {value: 269.6142606348487, sd: 2.513058429554384, n: 1, unit: m/s^2}
  - experiment: rod-drop
    conditions: {drop_height: 0.15}
    observables:
      insertion_depth: {value: 0.00989515177501856, sd: 0.0002281610116187397, n: 1, unit: m}
      peak_deceleration: {value: 485.2781539168152, sd: 6.932255489711792, n: 1, unit: m/s^2}
  - experiment: slope-friction
    conditions: {}
    observables:
      sliding_angle: {value: 15.624357934924886, sd: 0.5606154146503649, n: 1, unit: deg}
