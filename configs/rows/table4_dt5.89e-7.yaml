# Table 4, time step 5.89e-7 s: 30 elements, nodal, e = 0.0.
case: bar
name: table4_dt5.89e-7
bar: {young_modulus: 2.1e11, density: 7.9e3, length: 0.3, area: 9.0e-4, n_elements: 30, mass_matrix: consistent}
impactor: {mass: 2.133, velocity: 1.0}
coordinates: {kind: nodal}
impact: {restitution: 0.0}
integrator: {method: newmark, gamma: 0.5, beta: 0.25, time_step: 5.89e-07, end_time: 0.0006}
