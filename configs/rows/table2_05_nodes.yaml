# Table 2, 5 nodes (elements): nodal coordinates, e = 1, dt = 1e-6 s (the paper's unstated step).
case: bar
name: table2_05_nodes
bar: {young_modulus: 2.1e11, density: 7.9e3, length: 0.3, area: 9.0e-4, n_elements: 5, mass_matrix: consistent}
impactor: {mass: 2.133, velocity: 1.0}
coordinates: {kind: nodal}
impact: {restitution: 1.0}
integrator: {method: newmark, gamma: 0.5, beta: 0.25, time_step: 1e-06, end_time: 0.0006}
