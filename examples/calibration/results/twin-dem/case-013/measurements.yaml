source: physical
description: "twin case-013 of seed 6007: measurements with noise (sd = 0.08 x the spread over the box)"
records:
  - experiment: repose-funnel
    conditions: {outlet_height: 0.03, particles: 500}
    observables:
      repose_angle: {value: 31.342486154452242, sd: 0.8583628447420186, n: 1, unit: deg}
      pile_height: {value: 0.01607978180765813, sd: 0.0002872738240773081, n: 1, unit: m}
      pile_toe_radius: {value: 0.030825833366995486, sd: 0.00035180116898611747, n: 1, unit: m}
      bulk_density: {value: 1273.8331084192093, sd: 6.902756767137389, n: 1, unit: kg/m^3}
  - experiment: repose-funnel
    conditions: {outlet_height: 0.04, particles: 1000}
    observables:
      repose_angle: {value: 41.75726560642906, sd: 0.9234092728189728, n: 1, unit: deg}
      pile_height: {value: 0.021839519268285406, sd: 0.00042739472387945783, n: 1, unit: m}
      pile_toe_radius: {value: 0.033704254585489514, sd: 0.0003654791375714917, n: 1, unit: m}
      bulk_density: {value: 1366.179962831139, sd: 3.2592252400410127, n: 1, unit: kg/m^3}
  - experiment: rod-drop
    conditions: {drop_height: 0.05}
    observables:
      insertion_depth: {value: 0.005378172443974428, sd: 0.0002013089110275717, n: 1, unit: m}
      peak_deceleration: {value: 121.49193828569256, sd: 2.513058429554384, n: 1, unit: m/s^2}
  - experiment: rod-drop
    conditions: {drop_height: 0.15}
    observables:
      insertion_depth: {value: 0.01270037469926937, sd: 0.0002281610116187397, n: 1, unit: m}
      peak_deceleration: {value: 280.70268952070256, sd: 6.932255489711792, n: 1, unit: m/s^2}
  - experiment: slope-friction
    conditions: {}
    observables:
      sliding_angle: {value: 14.235553610378643, sd: 0.5606154146503649, n: 1, unit: deg}
