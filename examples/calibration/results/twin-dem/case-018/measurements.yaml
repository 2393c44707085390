source: physical
description: "twin case-018 of seed 6007: measurements with noise (sd = 0.08 x the spread over the box)"
records:
  - experiment: repose-funnel
    conditions: {outlet_height: 0.03, particles: 500}
    observables:
      repose_angle: {value: 25.50809068956674, sd: 0.8583628447420186, n: 1, unit: deg}
      pile_height: {value: 0.015874937026521173, sd: 0.0002872738240773081, n: 1, unit: m}
      pile_toe_radius: {value: 0.033602741400514946, sd: 0.00035180116898611747, n: 1, unit: m}
      bulk_density: {value: 1321.9445421095918, sd: 6.902756767137389, n: 1, unit: kg/m^3}
  - experiment: repose-funnel
    conditions: {outlet_height: 0.04, particles: 1000}
    observables:
      repose_angle: {value: 42.772205810339706, sd: 0.9234092728189728, n: 1, unit: deg}
      pile_height: {value: 0.022726258888686516, sd: 0.00042739472387945783, n: 1, unit: m}
      pile_toe_radius: {value: 0.03532755178618436, sd: 0.0003654791375714917, n: 1, unit: m}
      bulk_density: {value: 1390.4290980568928, sd: 3.2592252400410127, n: 1, unit: kg/m^3}
  - experiment: rod-drop
    conditions: {drop_height: 0.05}
    observables:
      insertion_depth: {value: 0.010990596566114837, sd: 0.0002013089110275717, n: 1, unit: m}
      peak_deceleration: {value: 125.157180009223, sd: 2.513058429554384, n: 1, unit: m/s^2}
  - experiment: rod-drop
    conditions: {drop_height: 0.15}
    observables:
      insertion_depth: {value: 0.0191139496057333, sd: 0.0002281610116187397, n: 1, unit: m}
      peak_deceleration: {value: 229.70288670863997, sd: 6.932255489711792, n: 1, unit: m/s^2}
  - experiment: slope-friction
    conditions: {}
    observables:
      sliding_angle: {value: 21.810439392281705, sd: 0.5606154146503649, n: 1, unit: deg}
