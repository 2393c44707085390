source: physical
description: "twin case-019 of seed 6007: measurements with noise (sd = 0.08 x the spread over the box)"
records:
  - experiment: repose-funnel
    conditions: {outlet_height: 0.03, particles: 500}
    observables:
      repose_angle: {value: 61.276813902062386, sd: 0.8583628447420186, n: 1, unit: deg}
      pile_height: {value: 0.02414778164604652, sd: 0.0002872738240773081, n: 1, unit: m}
      pile_toe_radius: {value: 0.023955330898090828, sd: 0.00035180116898611747, n: 1, unit: m}
      bulk_density: {value: 1318.1603486080537, sd: 6.902756767137389, n: 1, unit: kg/m^3}
  - experiment: repose-funnel
    conditions: {outlet_height: 0.04, particles: 1000}
    observables:
      repose_angle: {value: 58.62580196674152, sd: 0.9234092728189728, n: 1, unit: deg}
      pile_height: {value: 0.03474881580164169, sd: 0.00042739472387945783, n: 1, unit: m}
      pile_toe_radius: {value: 0.0246384719010802, sd: 0.0003654791375714917, n: 1, unit: m}
      bulk_density: {value: 1332.9665742722625, sd: 3.2592252400410127, n: 1, unit: kg/m^3}
  - experiment: rod-drop
    conditions: {drop_height: 0.05}
    observables:
      insertion_depth: {value: 0.007641106697572162, sd: 0.0002013089110275717, n: 1, unit: m}
      peak_deceleration: {value: 144.68855628850974, sd: 2.513058429554384, n: 1, unit: m/s^2}
  - experiment: rod-drop
    conditions: {drop_height: 0.15}
    observables:
      insertion_depth: {value: 0.016951837364273244, sd: 0.0002281610116187397, n: 1, unit: m}
      peak_deceleration: {value: 291.1684423234482, sd: 6.932255489711792, n: 1, unit: m/s^2}
  - experiment: slope-friction
    conditions: {}
    observables:
      sliding_angle: {value: 12.898478531995933, sd: 0.5606154146503649, n: 1, unit: deg}
