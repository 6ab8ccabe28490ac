# Figures 5 and 6: 20 modes of a 100-element bar, e = 1, the time step of Table 3
# (one tenth of the period of the continuous bar's 20th mode).
case: bar
name: bar_20_modes
bar: {young_modulus: 2.1e11, density: 7.9e3, length: 0.3, area: 9.0e-4, n_elements: 100, mass_matrix: consistent}
impactor: {mass: 2.133, velocity: 1.0}
coordinates: {kind: modal, n_modes: 20}
impact: {restitution: 1.0}
integrator: {method: newmark, gamma: 0.5, beta: 0.25, time_step: 5.96789e-7, end_time: 6.0e-4}
