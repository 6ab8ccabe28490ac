# Figure 4: 20 nodal co-ordinates, e = 1, the time step of Table 2.
case: bar
name: bar_20_nodes
bar: {young_modulus: 2.1e11, density: 7.9e3, length: 0.3, area: 9.0e-4, n_elements: 20, mass_matrix: consistent}
impactor: {mass: 2.133, velocity: 1.0}
coordinates: {kind: nodal}
impact: {restitution: 1.0}
integrator: {method: newmark, gamma: 0.5, beta: 0.25, time_step: 1.0e-6, end_time: 6.0e-4}
