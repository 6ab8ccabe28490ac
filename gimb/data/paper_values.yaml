# Published values of the 1998 paper "A critical study of the use of the generalized
# impulse-momentum balance equations in flexible multibody systems" (Tables 1-6 and the
# section-3 figures of the exact solution), as data.
#
# Every cell keeps the paper's printed string beside its value in SI units.  A table's
# columns say where gimb's reproduced value comes from (`source`: a path into a run's
# summary such as `periods[0].duration`, or the name of a derived quantity in
# gimb.report.extract) and how it is displayed (`scale`, `unit_label`).  Rows say which
# runs of the study they describe (`match`: dotted key -> value of the resolved case).
#
# `flag` marks a printed value that the analysis shows to be inconsistent, with a
# one-line reason and a pointer to the evidence.  `compare: magnitude` compares the
# absolute value of the reproduced number with the printed one.
#
# `choices` lists what the paper leaves unstated and what gimb uses to reproduce it.

paper: >-
  A critical study of the use of the generalized impulse-momentum balance equations in
  flexible multibody systems (Journal of Sound and Vibration, 1998)

flags:
  second_contact: &second_contact
    reason: >-
      the exact St Venant solution gives a gap of 0.5908 T, a second-period stress of
      0.3051 sigma0, a duration of 0.0382 T and a final velocity of -0.6989 v0; two
      independent exact methods agree on these, not on the printed figures
    evidence: REPRODUCTION.md (section 3); tests/test_exact.py
  table1_rounding: &table1_rounding
    reason: >-
      the exact solution of the 3-element balance is -13/74, 135/74, -18/37, 9/74 m/s;
      the printed value is one unit off in its last digit (-0.17568 rounds to -0.176,
      1.82432 to 1.824, 0.82432 to 0.824, -0.48649 to -0.486)
    evidence: tests/test_report_tables.py::test_table1_reproduces_exact_fractions
  sum_torque_cg: &sum_torque_cg
    reason: >-
      the sum of torque impulses reduced to the beam's centre of gravity cannot be
      reproduced by any definition tried; the paper does not state its post-processing
    evidence: "REPRODUCTION.md (Table 6: the rotating beam); gimb run configs/rotating_beam.yaml --json (sum_torque_impulse_cg)"
  rigid_torque_cg: &rigid_torque_cg
    reason: >-
      M/2 = 0.6828/2 = 0.3414 rounds to 0.341; the printed 0.342 is what halving the rounded
      M = 0.683 of eq. (13) gives
    evidence: eq. (13) of the paper; tests/test_report_tables.py::test_paper_values_are_complete_data
  sum_vertical_5_modes: &sum_vertical_5_modes
    reason: >-
      printed as a magnitude: with an odd number of bending modes the sum of vertical
      impulses is negative; compared by absolute value
    evidence: "REPRODUCTION.md (Table 6: the rotating beam); gimb run configs/rotating_beam.yaml --set coordinates.n_modes=5 --json (sum_vertical_impulse)"

tables:
  section3:
    title: Exact solution of the axial impact (paper, section 3), alpha = rho A L / m = 1
    runs: [exact]
    row_header: Quantity
    columns:
      value: {label: Value, unit: "1", kind: ratio}
    rows:
      - key: initial_stress
        label: "Initial contact stress (sigma0 = v0 sqrt(E rho))"
        source: initial_contact_stress
        per: sigma0
        cells: {value: {value: 1.0, printed: "1"}}
      - key: max_stress
        label: Maximum contact stress (sigma0)
        source: periods[0].max_contact_stress
        per: sigma0
        cells: {value: {value: 2.135, printed: "2.135"}}
      - key: time_of_max_stress
        label: Time of the maximum contact stress (T)
        source: time_of_max_contact_stress
        per: T
        cells: {value: {value: 1.0, printed: "1"}}
      - key: first_duration
        label: Duration of the first period of contact (T)
        source: periods[0].duration
        per: T
        cells: {value: {value: 1.534, printed: "1.534"}}
      - key: first_final_velocity
        label: Impactor velocity after the first period (v0)
        source: periods[0].final_velocity
        per: v0
        cells: {value: {value: -0.688, printed: "-0.688"}}
      - key: gap
        label: Interval between the first and second periods (T)
        source: second_contact_gap
        per: T
        cells: {value: {value: 0.594, printed: "0.594", flag: *second_contact}}
      - key: second_stress
        label: Initial and maximum contact stress in the second period (sigma0)
        source: periods[1].max_contact_stress
        per: sigma0
        cells: {value: {value: 0.274, printed: "0.274", flag: *second_contact}}
      - key: second_duration
        label: Duration of the second period of contact (T)
        source: periods[1].duration
        per: T
        cells: {value: {value: 0.035, printed: "0.035", flag: *second_contact}}
      - key: second_final_velocity
        label: Impactor velocity after the second period (v0)
        source: periods[1].final_velocity
        per: v0
        cells: {value: {value: -0.692, printed: "-0.692", flag: *second_contact}}
    choices:
      - "T = 2 L sqrt(rho/E) and sigma0 = v0 sqrt(E rho), as the paper defines them."

  "1":
    title: Solution of the generalized impulse-momentum balance equations for the axial impact on a cantilever beam (3 elements, e = 1)
    runs: [table1]
    row_header: ""
    columns:
      rigid_body: {label: Rigid body, unit: m/s}
      free_node: {label: Free-contact node, unit: m/s}
      interior_1: {label: Interior node 1, unit: m/s}
      interior_2: {label: Interior node 2, unit: m/s}
    rows:
      - key: initial
        label: Initial velocity (m/s)
        sources: {rigid_body: impactor_initial_velocity, free_node: zero, interior_1: zero, interior_2: zero}
        cells:
          rigid_body: {value: 1.0, printed: "1"}
          free_node: {value: 0.0, printed: "0"}
          interior_1: {value: 0.0, printed: "0"}
          interior_2: {value: 0.0, printed: "0"}
      - key: jump
        label: Velocity jump (m/s)
        sources:
          rigid_body: first_balance.impactor_jump
          free_node: first_balance.dof_jumps[-1]
          interior_1: first_balance.dof_jumps[-2]
          interior_2: first_balance.dof_jumps[-3]
        cells:
          rigid_body: {value: -0.175, printed: "-0.175", flag: *table1_rounding}
          free_node: {value: 1.825, printed: "1.825", flag: *table1_rounding}
          interior_1: {value: -0.487, printed: "-0.487", flag: *table1_rounding}
          interior_2: {value: 0.122, printed: "0.122"}
      - key: final
        label: Final velocity (m/s)
        sources:
          rigid_body: impactor_velocity_after_first_balance
          free_node: first_balance.dof_jumps[-1]
          interior_1: first_balance.dof_jumps[-2]
          interior_2: first_balance.dof_jumps[-3]
        cells:
          rigid_body: {value: 0.825, printed: "0.825", flag: *table1_rounding}
          free_node: {value: 1.825, printed: "1.825", flag: *table1_rounding}
          interior_1: {value: -0.487, printed: "-0.487", flag: *table1_rounding}
          interior_2: {value: 0.122, printed: "0.122"}
    choices:
      - "Interior node 1 is the node next to the free-contact node, interior node 2 the one next to the clamp (the printed jumps alternate in sign and shrink away from the contact)."
      - "The bar's nodes start at rest, so the final velocities of the bar's nodes equal their jumps."

  "2":
    title: Influence of the number of flexible co-ordinates (nodal, e = 1)
    study: table2
    runs: [exact]
    row_header: Number of nodes
    row_key: bar.n_elements
    columns: &bar_columns
      first_duration: {label: "Duration, first period", unit: s, scale: 1.0e-4, unit_label: "×10⁻⁴ s", source: first_period_duration}
      duration: {label: Duration of impact, unit: s, scale: 1.0e-4, unit_label: "×10⁻⁴ s", source: impact_duration}
      first_final_velocity: {label: "Final velocity, first period", unit: m/s, source: first_period_final_velocity}
      final_velocity: {label: Final velocity, unit: m/s, source: final_velocity}
      n_balances: {label: Number of balances, unit: "1", kind: count, source: n_balances}
    rows:
      - key: "5"
        label: "5"
        match: {solver: gimb, coordinates.kind: nodal, impact.restitution: 1.0, integrator.time_step: 1.0e-6, bar.n_elements: 5}
        cells:
          duration: {value: 1.56e-4, printed: "1.56"}
          final_velocity: {value: -0.702, printed: "-0.702"}
          n_balances: {value: 12, printed: "12"}
      - key: "10"
        label: "10"
        match: {solver: gimb, coordinates.kind: nodal, impact.restitution: 1.0, integrator.time_step: 1.0e-6, bar.n_elements: 10}
        cells:
          duration: {value: 1.78e-4, printed: "1.78"}
          final_velocity: {value: -0.715, printed: "-0.715"}
          n_balances: {value: 30, printed: "30"}
      - key: "20"
        label: "20"
        match: {solver: gimb, coordinates.kind: nodal, impact.restitution: 1.0, integrator.time_step: 1.0e-6, bar.n_elements: 20}
        cells:
          first_duration: {value: 1.82e-4, printed: "1.82"}
          duration: {value: 2.54e-4, printed: "2.54"}
          first_final_velocity: {value: -0.687, printed: "-0.687"}
          final_velocity: {value: -0.695, printed: "-0.695"}
          n_balances: {value: 63, printed: "63"}
      - key: exact
        label: Exact solution
        match: {solver: exact}
        sources: {n_balances: none}
        cells:
          first_duration: {value: 1.78e-4, printed: "1.78"}
          duration: {value: 2.52e-4, printed: "2.52"}
          first_final_velocity: {value: -0.688, printed: "-0.688"}
          final_velocity: {value: -0.692, printed: "-0.692", flag: *second_contact}
    choices:
      - "Time step dt = 1e-6 s (not printed in the paper)."
      - "\"Number of nodes\" is the number of elements (the free nodes left once the clamp is eliminated)."
      - "Bracketed first-period figures: the balances are split into contact periods at a silent interval longer than T/4 during which the impactor already moves away (gimb.summary)."

  "3":
    title: Influence of the coefficient of restitution (20 mode shapes from 100 finite elements)
    study: table3
    runs: [exact]
    row_header: e
    row_key: impact.restitution
    columns:
      first_duration: {label: "Duration, first period", unit: s, scale: 1.0e-4, unit_label: "×10⁻⁴ s", source: first_period_duration}
      duration: {label: Duration of impact, unit: s, scale: 1.0e-4, unit_label: "×10⁻⁴ s", source: impact_duration}
      final_velocity: {label: Final velocity after 2nd period, unit: m/s, source: final_velocity}
      n_balances: {label: Number of balances, unit: "1", kind: count, source: n_balances}
    rows:
      - key: "1"
        label: "1"
        match: {solver: gimb, coordinates.kind: modal, coordinates.n_modes: 20, bar.n_elements: 100, integrator.time_step: 5.96788625770441e-7, impact.restitution: 1.0}
        cells:
          first_duration: {value: 1.71e-4, printed: "1.71"}
          duration: {value: 2.49e-4, printed: "2.49"}
          final_velocity: {value: -0.712, printed: "-0.712"}
          n_balances: {value: 49, printed: "49"}
      - key: "0.7"
        label: "0.7"
        match: {solver: gimb, coordinates.kind: modal, coordinates.n_modes: 20, bar.n_elements: 100, integrator.time_step: 5.96788625770441e-7, impact.restitution: 0.7}
        cells:
          first_duration: {value: 1.80e-4, printed: "1.80"}
          duration: {value: 2.46e-4, printed: "2.46"}
          final_velocity: {value: -0.741, printed: "-0.741"}
          n_balances: {value: 296, printed: "296"}
      - key: "0.3"
        label: "0.3"
        match: {solver: gimb, coordinates.kind: modal, coordinates.n_modes: 20, bar.n_elements: 100, integrator.time_step: 5.96788625770441e-7, impact.restitution: 0.3}
        cells:
          first_duration: {value: 1.86e-4, printed: "1.86"}
          duration: {value: 2.47e-4, printed: "2.47"}
          final_velocity: {value: -0.712, printed: "-0.712"}
          n_balances: {value: 338, printed: "338"}
      - key: "0"
        label: "0"
        match: {solver: gimb, coordinates.kind: modal, coordinates.n_modes: 20, bar.n_elements: 100, integrator.time_step: 5.96788625770441e-7, impact.restitution: 0.0}
        cells:
          first_duration: {value: 1.94e-4, printed: "1.94"}
          duration: {value: 2.46e-4, printed: "2.46"}
          final_velocity: {value: -0.615, printed: "-0.615"}
          n_balances: {value: 352, printed: "352"}
      - key: exact
        label: Exact solution
        match: {solver: exact}
        sources: {n_balances: none}
        cells:
          first_duration: {value: 1.78e-4, printed: "1.78"}
          duration: {value: 2.52e-4, printed: "2.52"}
          final_velocity: {value: -0.692, printed: "-0.692", flag: *second_contact}
    choices:
      - "Time step dt = 5.96789e-7 s, one tenth of the period of the 20th mode of the continuous bar, 2 pi / (39 pi c / (2 L)) / 10 with c = sqrt(E / rho) (not printed in the paper)."

  "4":
    title: Influence of the time step (e = 0, 30 elements)
    study: table4
    row_header: Time step (s)
    row_key: integrator.time_step
    columns: &step_columns
      duration: {label: "Duration of impact (two periods)", unit: s, scale: 1.0e-4, unit_label: "×10⁻⁴ s", source: impact_duration}
      final_velocity: {label: Final velocity, unit: m/s, source: final_velocity}
      n_balances: {label: Number of balances, unit: "1", kind: count, source: n_balances}
      energy_loss: {label: Energy loss, unit: "%", unit_label: "% of initial energy", source: energy_loss_percent}
    rows:
      - {key: "5.89e-7", label: "5.89e-7", match: {solver: gimb, bar.n_elements: 30, coordinates.kind: nodal, impact.restitution: 0.0, integrator.time_step: 5.89e-7},
         cells: {duration: {value: 2.47e-4, printed: "2.47"}, final_velocity: {value: -0.42, printed: "-0.42"},
                 n_balances: {value: 400, printed: "400"}, energy_loss: {value: 74, printed: "74%"}}}
      - {key: "2.95e-7", label: "2.95e-7", match: {solver: gimb, bar.n_elements: 30, coordinates.kind: nodal, impact.restitution: 0.0, integrator.time_step: 2.95e-7},
         cells: {duration: {value: 2.48e-4, printed: "2.48"}, final_velocity: {value: -0.58, printed: "-0.58"},
                 n_balances: {value: 731, printed: "731"}, energy_loss: {value: 52, printed: "52%"}}}
      - {key: "9.82e-8", label: "9.82e-8", match: {solver: gimb, bar.n_elements: 30, coordinates.kind: nodal, impact.restitution: 0.0, integrator.time_step: 9.82e-8},
         cells: {duration: {value: 2.51e-4, printed: "2.51"}, final_velocity: {value: -0.75, printed: "-0.75"},
                 n_balances: {value: 1954, printed: "1954"}, energy_loss: {value: 24, printed: "24%"}}}
      - {key: "5.89e-8", label: "5.89e-8", match: {solver: gimb, bar.n_elements: 30, coordinates.kind: nodal, impact.restitution: 0.0, integrator.time_step: 5.89e-8},
         cells: {duration: {value: 2.51e-4, printed: "2.51"}, final_velocity: {value: -0.73, printed: "-0.73"},
                 n_balances: {value: 3117, printed: "3117"}, energy_loss: {value: 16, printed: "16%"}}}
    choices:
      - "The printed time steps, used as printed."
      - "Energy loss is relative to the total energy before the first balance (the impactor touches the bar at t = 0)."

  "5":
    title: Influence of the time step (e = 0.3, 30 elements)
    study: table5
    row_header: Time step (s)
    row_key: integrator.time_step
    columns: *step_columns
    rows:
      - {key: "5.89e-7", label: "5.89e-7", match: {solver: gimb, bar.n_elements: 30, coordinates.kind: nodal, impact.restitution: 0.3, integrator.time_step: 5.89e-7},
         cells: {duration: {value: 2.47e-4, printed: "2.47"}, final_velocity: {value: -0.57, printed: "-0.57"},
                 n_balances: {value: 365, printed: "365"}, energy_loss: {value: 54, printed: "54%"}}}
      - {key: "2.95e-7", label: "2.95e-7", match: {solver: gimb, bar.n_elements: 30, coordinates.kind: nodal, impact.restitution: 0.3, integrator.time_step: 2.95e-7},
         cells: {duration: {value: 2.48e-4, printed: "2.48"}, final_velocity: {value: -0.69, printed: "-0.69"},
                 n_balances: {value: 680, printed: "680"}, energy_loss: {value: 34, printed: "34%"}}}
      - {key: "9.82e-8", label: "9.82e-8", match: {solver: gimb, bar.n_elements: 30, coordinates.kind: nodal, impact.restitution: 0.3, integrator.time_step: 9.82e-8},
         cells: {duration: {value: 2.51e-4, printed: "2.51"}, final_velocity: {value: -0.73, printed: "-0.73"},
                 n_balances: {value: 1849, printed: "1849"}, energy_loss: {value: 14, printed: "14%"}}}
      - {key: "5.89e-8", label: "5.89e-8", match: {solver: gimb, bar.n_elements: 30, coordinates.kind: nodal, impact.restitution: 0.3, integrator.time_step: 5.89e-8},
         cells: {duration: {value: 2.51e-4, printed: "2.51"}, final_velocity: {value: -0.72, printed: "-0.72"},
                 n_balances: {value: 2907, printed: "2907"}, energy_loss: {value: 9, printed: "9%"}}}
    choices:
      - "The printed time steps, used as printed."
      - "Energy loss is relative to the total energy before the first balance."

  "6":
    title: Impulse-momentum balances for the impact on a radially rotating beam
    study: table6
    runs: [rigid_beam]
    row_header: No. of modes
    row_key: coordinates.n_modes
    ensemble: rigid_body.initial_gap
    columns:
      final_velocity: {label: Final velocity, unit: m/s, source: final_velocity}
      period: {label: Period of balances, unit: s, source: period_of_balances}
      n_balances: {label: No. of balances, unit: "1", kind: count, source: n_balances}
      mean_jump: {label: Averaged velocity jump, unit: m/s, source: mean_velocity_jump}
      sum_torque_cg: {label: "Sum M_cg", unit: "kg m^2/s", source: sum_torque_impulse_cg}
      sum_vertical: {label: "Sum P_cg", unit: "kg m/s", source: sum_vertical_impulse}
    rows:
      - key: "5"
        label: "5"
        match: {coordinates.kind: modal, coordinates.n_modes: 5}
        cells:
          final_velocity: {value: 1.874, printed: "1.874"}
          period: {value: 1.53e-2, printed: "1.53e-2"}
          n_balances: {value: 15, printed: "15"}
          mean_jump: {value: 0.129, printed: "0.129"}
          sum_torque_cg: {value: 8.43e-3, printed: "8.43e-3", flag: *sum_torque_cg}
          sum_vertical: {value: 2.78e-1, printed: "2.78e-1", compare: magnitude, flag: *sum_vertical_5_modes}
      - key: "10"
        label: "10"
        match: {coordinates.kind: modal, coordinates.n_modes: 10}
        cells:
          final_velocity: {value: 1.786, printed: "1.786"}
          period: {value: 1.32e-2, printed: "1.32e-2"}
          n_balances: {value: 34, printed: "34"}
          mean_jump: {value: 0.054, printed: "0.054"}
          sum_torque_cg: {value: 1.17e-2, printed: "1.17e-2", flag: *sum_torque_cg}
          sum_vertical: {value: 1.68e-1, printed: "1.68e-1"}
      - key: "15"
        label: "15"
        match: {coordinates.kind: modal, coordinates.n_modes: 15}
        cells:
          final_velocity: {value: 1.736, printed: "1.736"}
          period: {value: 1.31e-2, printed: "1.31e-2"}
          n_balances: {value: 51, printed: "51"}
          mean_jump: {value: 0.035, printed: "0.035"}
          sum_torque_cg: {value: 2.2e-3, printed: "2.2e-3", flag: *sum_torque_cg}
          sum_vertical: {value: 1.09e-1, printed: "1.09e-1"}
      - key: rigid
        label: Rigid solids
        match: {coordinates.kind: rigid}
        cells:
          final_velocity: {value: 1.943, printed: "1.943"}
          period: {value: 0.0, printed: "0"}
          n_balances: {value: 1, printed: "1"}
          mean_jump: {value: 2.0, printed: "2"}
          sum_torque_cg: {value: 0.342, printed: "0.342", flag: *rigid_torque_cg}
          sum_vertical: {value: 2.276, printed: "2.276"}
    choices:
      - "The balance sequence is chaotic (a 1e-15 m change of the first-contact gap changes it after about 20 balances): each number of modes is an ensemble over rigid_body.initial_gap, reported as mean, standard deviation and range."
      - "Eq. (12) as printed has a sign slip; the published rigid-solid numbers correspond to M = m L (v+ - v-)."
