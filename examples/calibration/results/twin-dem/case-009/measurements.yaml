source: physical
description: "twin case-009 of seed 6007: measurements with noise (sd = 0.08 x the spread over the box)"
records:
  - experiment: repose-funnel
    conditions: {outlet_height: 0.03, particles: 500}
    observables:
      repose_angle: {value: 59.45087551628411, sd: 0.8583628447420186, n: 1, unit: deg}
      pile_height: {value: 0.02072620960292409, sd: 0.0002872738240773081, n: 1, unit: m}
      pile_toe_radius: {value: 0.02319271015445887, sd: 0.00035180116898611747, n: 1, unit: m}
      bulk_density: {value: 1303.9963869051435, sd: 6.902756767137389, n: 1, unit: kg/m^3}
  - experiment: repose-funnel
    conditions: {outlet_height: 0.04, particles: 1000}
    observables:
      repose_angle: {value: 52.50637130218423, sd: 0.9234092728189728, n: 1, unit: deg}
      pile_height: {value: 0.02842312358868252, sd: 0.00042739472387945783, n: 1, unit: m}
      pile_toe_radius: {value: 0.024536011894682738, sd: 0.0003654791375714917, n: 1, unit: m}
      bulk_density: {value: 1294.129795507582, sd: 3.2592252400410127, n: 1, unit: kg/m^3}
  - experiment: rod-drop
    conditions: {drop_height: 0.05}
    observables:
      insertion_depth: {value: 0.0076140843995935095, sd: 0.0002013089110275717, n: 1, unit: m}
      peak_deceleration: {value: 202.17332987562648, sd: 2.513058429554384, n: 1, unit: m/s^2}
  - experiment: rod-drop
    conditions: {drop_height: 0.15}
    observables:
      insertion_depth: {value: 0.016139693820671094, sd: 0.0002281610116187397, n: 1, unit: m}
      peak_deceleration: {value: 383.700617947974, sd: 6.932255489711792, n: 1, unit: m/s^2}
  - experiment: slope-friction
    conditions: {}
    observables:
      sliding_angle: {value: 20.42160247365683, sd: 0.5606154146503649, n: 1, unit: deg}
