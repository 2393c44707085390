source: physical
description: "twin case-004 of seed 6007: measurements with noise (sd = 0.08 x the spread over the box)"
records:
  - experiment: repose-funnel
    conditions: {outlet_height: 0.03, particles: 500}
    observables:
      repose_angle: {value: 37.30076325018399, sd: 0.8583628447420186, n: 1, unit: deg}
      pile_height: {value: 0.015344123122299387, sd: 0.0002872738240773081, n: 1, unit: m}
      pile_toe_radius: {value: 0.031067054424622063, sd: 0.00035180116898611747, n: 1, unit: m}
      bulk_density: {value: 1271.2714672004718, sd: 6.902756767137389, n: 1, unit: kg/m^3}
  - experiment: repose-funnel
    conditions: {outlet_height: 0.04, particles: 1000}
    observables:
      repose_angle: {value: 53.95710274134514, sd: 0.9234092728189728, n: 1, unit: deg}
      pile_height: {value: 0.022201909523563285, sd: 0.00042739472387945783, n: 1, unit: m}
      pile_toe_radius: {value: 0.032977290413350714, sd: 0.0003654791375714917, n: 1, unit: m}
      bulk_density: {value: 1349.1226008563576, sd: 3.2592252400410127, n: 1, unit: kg/m^3}
  - experiment: rod-drop
    conditions: {drop_height: 0.05}
    observables:
      insertion_depth: {value: 0.0057809340601626845, sd: 0.0002013089110275717, n: 1, unit: m}
      peak_deceleration: {value: 218.09790732219577, sd: 2.513058429554384, n: 1, unit: m/s^2}
  - experiment: rod-drop
    conditions: {drop_height: 0.15}
    observables:
      insertion_depth: {value: 0.013178579501966233, sd: 0.0002281610116187397, n: 1, unit: m}
      peak_deceleration: {value: 447.0976979478354, sd: 6.932255489711792, n: 1, unit: m/s^2}
  - experiment: slope-friction
    conditions: {}
    observables:
      sliding_angle: {value: 17.11224093591221, sd: 0.5606154146503649, n: 1, unit: deg}
