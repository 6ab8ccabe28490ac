# Table 2: the paper's bar (nodal, consistent mass) struck at 1 m/s by 2.133 kg, e = 1,
# dt = 1e-6 s, for 5, 10 and 20 elements.  Expected balances: 12, 30, 63.
case: bar
bar: {young_modulus: 2.1e11, density: 7.9e3, length: 0.3, area: 9.0e-4, n_elements: 5, mass_matrix: consistent}
impactor: {mass: 2.133, velocity: 1.0}
coordinates: {kind: nodal}
impact: {restitution: 1.0}
integrator: {method: newmark, gamma: 0.5, beta: 0.25, time_step: 1.0e-6, end_time: 6.0e-4}
sweep:
  name: table2
  zip:
    - bar.n_elements: [5, 10, 20]
