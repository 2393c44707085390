source: physical
description: "twin case-003 of seed 6007: measurements with noise (sd = 0.08 x the spread over the box)"
records:
  - experiment: repose-funnel
    conditions: {outlet_height: 0.03, particles: 500}
    observables:
      repose_angle: {value: 29.61009611693261, sd: 0.8583628447420186, n: 1, unit: deg}
      pile_height: {value: 0.01718124876204649, sd: 0.0002872738240773081, n: 1, unit: m}
      pile_toe_radius: {value: 0.03206483167441382, sd: 0.00035180116898611747, n: 1, unit: m}
      bulk_density: {value: 1340.5316561786917, sd: 6.902756767137389, n: 1, unit: kg/m^3}
  - experiment: repose-funnel
    conditions: {outlet_height: 0.04, particles: 1000}
    observables:
      repose_angle: {value: 33.43924778136453, sd: 0.9234092728189728, n: 1, unit: deg}
      pile_height: {value: 0.02167855465068544, sd: 0.00042739472387945783, n: 1, unit: m}
      pile_toe_radius: {value: 0.03849142961069328, sd: 0.0003654791375714917, n: 1, unit: m}
      bulk_density: {value: 1418.6235273480008, sd: 3.2592252400410127, n: 1, unit: kg/m^3}
  - experiment: rod-drop
    conditions: {drop_height: 0.05}
    observables:
      insertion_depth: {value: 0.013262100744717741, sd: 0.0002013089110275717, n: 1, unit: m}
      peak_deceleration: {value: 184.0410272065725, sd: 2.513058429554384, n: 1, unit: m/s^2}
  - experiment: rod-drop
    conditions: {drop_height: 0.15}
    observables:
      insertion_depth: {value: 0.014774688434012629, sd: 0.0002281610116187397, n: 1, unit: m}
      peak_deceleration: {value: 403.0329603563493, sd: 6.932255489711792, n: 1, unit: m/s^2}
  - experiment: slope-friction
    conditions: {}
    observables:
      sliding_angle: {value: 60, sd: 0.5606154146503649, n: 1, unit: deg, bound: lower}
