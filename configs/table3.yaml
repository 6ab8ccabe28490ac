# Table 3: 20 modes of the 100-element bar, dt = one tenth of the period of the 20th mode
# of the continuous bar, 2*pi/(39*pi*c/(2L))/10 with c = sqrt(E/rho), for four values of e.
# Expected balances: 49, 296, 338, 352.
case: bar
bar: {young_modulus: 2.1e11, density: 7.9e3, length: 0.3, area: 9.0e-4, n_elements: 100, mass_matrix: consistent}
impactor: {mass: 2.133, velocity: 1.0}
coordinates: {kind: modal, n_modes: 20}
impact: {restitution: 1.0}
integrator: {method: newmark, gamma: 0.5, beta: 0.25, time_step: 5.96788625770441e-07, end_time: 6.0e-4}
sweep:
  name: table3
  axes:
    impact.restitution: [1.0, 0.7, 0.3, 0.0]
