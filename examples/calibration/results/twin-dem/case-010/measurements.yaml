source: physical
description: "twin case-010 of seed 6007: measurements with noise (sd = 0.08 x the spread over the box)"
records:
  - experiment: repose-funnel
    conditions: {outlet_height: 0.03, particles: 500}
    observables:
      repose_angle: {value: 28.756663473770022, sd: 0.8583628447420186, n: 1, unit: deg}
      pile_height: {value: 0.015207130930806584, sd: 0.0002872738240773081, n: 1, unit: m}
      pile_toe_radius: {value: 0.0278777576782625, sd: 0.00035180116898611747, n: 1, unit: m}
      bulk_density: {value: 1301.3250009104981, sd: 6.902756767137389, n: 1, unit: kg/m^3}
  - experiment: repose-funnel
    conditions: {outlet_height: 0.04, particles: 1000}
    observables:
      repose_angle: {value: 41.20879500291729, sd: 0.9234092728189728, n: 1, unit: deg}
      pile_height: {value: 0.020132423088625027, sd: 0.00042739472387945783, n: 1, unit: m}
      pile_toe_radius: {value: 0.0348833868862088, sd: 0.0003654791375714917, n: 1, unit: m}
      bulk_density: {value: 1383.4751245107545, sd: 3.2592252400410127, n: 1, unit: kg/m^3}
  - experiment: rod-drop
    conditions: {drop_height: 0.05}
    observables:
      insertion_depth: {value: 0.005832815413179218, sd: 0.0002013089110275717, n: 1, unit: m}
      peak_deceleration: {value: 185.44673941702524, sd: 2.513058429554384, n: 1, unit: m/s^2}
  - experiment: rod-drop
    conditions: {drop_height: 0.15}
    observables:
      insertion_depth: {value: 0.011568594054399231, sd: 0.0002281610116187397, n: 1, unit: m}
      peak_deceleration: {value: 344.3922498092709, sd: 6.932255489711792, n: 1, unit: m/s^2}
  - experiment: slope-friction
    conditions: {}
    observables:
      sliding_angle: {value: 27.174203865024886, sd: 0.5606154146503649, n: 1, unit: deg}
