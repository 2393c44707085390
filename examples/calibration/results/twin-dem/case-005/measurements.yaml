source: physical
description: "twin case-005 of seed 6007: measurements with noise (sd = 0.08 x the spread over the box)"
records:
  - experiment: repose-funnel
    conditions: {outlet_height: 0.03, particles: 500}
    observables:
      repose_angle: {value: 17.15628820991885, sd: 0.8583628447420186, n: 1, unit: deg}
      pile_height: {value: 0.014616440230997587, sd: 0.0002872738240773081, n: 1, unit: m}
      pile_toe_radius: {value: 0.033484422715418814, sd: 0.00035180116898611747, n: 1, unit: m}
      bulk_density: {value: 859.2576333563226, sd: 6.902756767137389, n: 1, unit: kg/m^3}
  - experiment: repose-funnel
    conditions: {outlet_height: 0.04, particles: 1000}
    observables:
      repose_angle: {value: 31.813257375471995, sd: 0.9234092728189728, n: 1, unit: deg}
      pile_height: {value: 0.018152444355854135, sd: 0.00042739472387945783, n: 1, unit: m}
      pile_toe_radius: {value: 0.042943973206799255, sd: 0.0003654791375714917, n: 1, unit: m}
      bulk_density: {value: 1459.8681271015007, sd: 3.2592252400410127, n: 1, unit: kg/m^3}
  - experiment: rod-drop
    conditions: {drop_height: 0.05}
    observables:
      insertion_depth: {value: 0.007257151403077856, sd: 0.0002013089110275717, n: 1, unit: m}
      peak_deceleration: {value: 193.1285968774035, sd: 2.513058429554384, n: 1, unit: m/s^2}
  - experiment: rod-drop
    conditions: {drop_height: 0.15}
    observables:
      insertion_depth: {value: 0.012287338830073992, sd: 0.0002281610116187397, n: 1, unit: m}
      peak_deceleration: {value: 372.83692133365435, sd: 6.932255489711792, n: 1, unit: m/s^2}
  - experiment: slope-friction
    conditions: {}
    observables:
      sliding_angle: {value: 45.8841414284734, sd: 0.5606154146503649, n: 1, unit: deg}
