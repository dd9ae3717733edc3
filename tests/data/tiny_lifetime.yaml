# Tiny lifetime study for the end-to-end workflow test (20 blocks of 1.2 h, one road class).
study: ci_lifetime
seed: 5
bridges:
  - name: span15
    spans: [15.0]
    flexural_rigidity: 8.0e9
    mass_per_length: 8000.0
    modes: 4
    damping_ratio: 0.02
traffic:
  - name: trucks
    sampler:
      n_vehicles: 6
      classes: {M2: 1, M4: 1, M6: 1}
      lanes: [{lane: 0, direction: 1}, {lane: 1, direction: -1}]
      spacing: {distribution: gamma, shape: 1.5, mean: 1500.0}
      speed: {distribution: uniform, min: 15.0, max: 25.0}
road_classes: [B]
events_per_bridge: 3
lead_in_length: 20.0
keep_histories: 1
solver: {method: coupled, time_step: 0.01}
chunk_size: 10
lifetime:
  duration_days: 1.0
  block_days: 0.05
  days_per_year: 250
  critical_events_per_block: 1
  fatigue_events_per_block: 1
  time_step: 0.02
  bootstrap_samples: 20
fatigue:
  detail_category: 36
  section_modulus: 0.02
