source: physical
description: "twin case-012 of seed 6007: measurements with noise (sd = 0.08 x the spread over the box)"
records:
  - experiment: repose-funnel
    conditions: {outlet_height: 0.03, particles: 500}
    observables:
      repose_angle: {value: 44.69340384142449, sd: 0.8583628447420186, n: 1, unit: deg}
      pile_height: {value: 0.0185516105756013, sd: 0.0002872738240773081, n: 1, unit: m}
      pile_toe_radius: {value: 0.025829532947951178, sd: 0.00035180116898611747, n: 1, unit: m}
      bulk_density: {value: 1316.0247474930848, sd: 6.902756767137389, n: 1, unit: kg/m^3}
  - experiment: repose-funnel
    conditions: {outlet_height: 0.04, particles: 1000}
    observables:
      repose_angle: {value: 50.81000793477495, sd: 0.9234092728189728, n: 1, unit: deg}
      pile_height: {value: 0.027283825416969918, sd: 0.00042739472387945783, n: 1, unit: m}
      pile_toe_radius: {value: 0.03405073146445945, sd: 0.0003654791375714917, n: 1, unit: m}
      bulk_density: {value: 1343.7349966852744, sd: 3.2592252400410127, n: 1, unit: kg/m^3}
  - experiment: rod-drop
    conditions: {drop_height: 0.05}
    observables:
      insertion_depth: {value: 0.005982828408135307, sd: 0.0002013089110275717, n: 1, unit: m}
      peak_deceleration: {value: 123.01955528873799, sd: 2.513058429554384, n: 1, unit: m/s^2}
  - experiment: rod-drop
    conditions: {drop_height: 0.15}
    observables:
      insertion_depth: {value: 0.00880527389205794, sd: 0.0002281610116187397, n: 1, unit: m}
      peak_deceleration: {value: 254.8467861193443, sd: 6.932255489711792, n: 1, unit: m/s^2}
  - experiment: slope-friction
    conditions: {}
    observables:
      sliding_angle: {value: 15.969589711032727, sd: 0.5606154146503649, n: 1, unit: deg}
