source: physical
description: "twin case-014 of seed 6007: measurements with noise (sd = 0.08 x the spread over the box)"
records:
  - experiment: repose-funnel
    conditions: {outlet_height: 0.03, particles: 500}
    observables:
      repose_angle: {value: 32.97172116842891, sd: 0.8583628447420186, n: 1, unit: deg}
      pile_height: {value: 0.016103933087047564, sd: 0.0002872738240773081, n: 1, unit: m}
      pile_toe_radius: {value: 0.025433333278884453, sd: 0.00035180116898611747, n: 1, unit: m}
      bulk_density: {value: 1395.5524342948468, sd: 6.902756767137389, n: 1, unit: kg/m^3}
  - experiment: repose-funnel
    conditions: {outlet_height: 0.04, particles: 1000}
    observables:
      repose_angle: {value: 40.611890342845754, sd: 0.9234092728189728, n: 1, unit: deg}
      pile_height: {value: 0.02349278895903189, sd: 0.00042739472387945783, n: 1, unit: m}
      pile_toe_radius: {value: 0.034181338262632775, sd: 0.0003654791375714917, n: 1, unit: m}
      bulk_density: {value: 1373.6625199750047, sd: 3.2592252400410127, n: 1, unit: kg/m^3}
  - experiment: rod-drop
    conditions: {drop_height: 0.05}
    observables:
      insertion_depth: {value: 0.008262491562308742, sd: 0.0002013089110275717, n: 1, unit: m}
      peak_deceleration: {value: 112.12732140773151, sd: 2.513058429554384, n: 1, unit: m/s^2}
  - experiment: rod-drop
    conditions: {drop_height: 0.15}
    observables:
      insertion_depth: {value: 0.014523336167674988, sd: 0.0002281610116187397, n: 1, unit: m}
      peak_deceleration: {value: 196.23561608282054, sd: 6.932255489711792, n: 1, unit: m/s^2}
  - experiment: slope-friction
    conditions: {}
    observables:
      sliding_angle: {value: 24.975034114305963, sd: 0.5606154146503649, n: 1, unit: deg}
