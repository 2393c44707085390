source: physical
description: "twin case-017 of seed 6007: measurements with noise (sd = 0.08 x the spread over the box)"
records:
  - experiment: repose-funnel
    conditions: {outlet_height: 0.03, particles: 500}
    observables:
      repose_angle: {value: 40.49701848630684, sd: 0.8583628447420186, n: 1, unit: deg}
      pile_height: {value: 0.017245026685906214, sd: 0.0002872738240773081, n: 1, unit: m}
      pile_toe_radius: {value: 0.027619762759053687, sd: 0.00035180116898611747, n: 1, unit: m}
      bulk_density: {value: 1384.2079855390205, sd: 6.902756767137389, n: 1, unit: kg/m^3}
  - experiment: repose-funnel
    conditions: {outlet_height: 0.04, particles: 1000}
    observables:
      repose_angle: {value: 51.47425108995877, sd: 0.9234092728189728, n: 1, unit: deg}
      pile_height: {value: 0.024200936870670115, sd: 0.00042739472387945783, n: 1, unit: m}
      pile_toe_radius: {value: 0.029845329115058265, sd: 0.0003654791375714917, n: 1, unit: m}
      bulk_density: {value: 1384.0545855733003, sd: 3.2592252400410127, n: 1, unit: kg/m^3}
  - experiment: rod-drop
    conditions: {drop_height: 0.05}
    observables:
      insertion_depth: {value: 0.010300816922671714, sd: 0.0002013089110275717, n: 1, unit: m}
      peak_deceleration: {value: 138.73075909618285, sd: 2.513058429554384, n: 1, unit: m/s^2}
  - experiment: rod-drop
    conditions: {drop_height: 0.15}
    observables:
      insertion_depth: {value: 0.015434393523584092, sd: 0.0002281610116187397, n: 1, unit: m}
      peak_deceleration: {value: 286.51557781693157, sd: 6.932255489711792, n: 1, unit: m/s^2}
  - experiment: slope-friction
    conditions: {}
    observables:
      sliding_angle: {value: 14.556660992911244, sd: 0.5606154146503649, n: 1, unit: deg}
