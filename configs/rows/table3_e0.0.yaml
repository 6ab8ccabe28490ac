# Table 3, e = 0.0: 20 modes of 100 elements, dt = one tenth of the period of the continuous bar's 20th mode.
case: bar
name: table3_e0.0
bar: {young_modulus: 2.1e11, density: 7.9e3, length: 0.3, area: 9.0e-4, n_elements: 100, mass_matrix: consistent}
impactor: {mass: 2.133, velocity: 1.0}
coordinates: {kind: modal, n_modes: 20}
impact: {restitution: 0.0}
integrator: {method: newmark, gamma: 0.5, beta: 0.25, time_step: 5.96788625770441e-07, end_time: 0.0006}
