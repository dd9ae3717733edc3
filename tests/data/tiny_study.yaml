# Tiny study for the end-to-end workflow test (well under a minute).
study: ci_tiny
seed: 11
bridges:
  - name: span15
    spans: [15.0]
    flexural_rigidity: 8.0e9
    mass_per_length: 8000.0
    modes: 4
    damping_ratio: 0.02
traffic:
  - name: light
    sampler:
      n_vehicles: 12
      lanes: [{lane: 0, direction: 1}, {lane: 1, direction: -1}]
      spacing: {distribution: gamma, shape: 2.0, mean: 120.0}
      speed: {distribution: uniform, min: 12.0, max: 25.0}
  - name: dense                     # TVDUM busy gaps: never an empty deck, so platoons
    sampler:
      operation: busy
      n_vehicles: 13
      speed: {distribution: fixed, value: 15.0}
    events: {method: platoon, vehicles_per_event: 6}
road_classes: [A, C]
events_per_bridge: 5
lead_in_length: 20.0
keep_histories: 2
solver: {method: coupled, time_step: 0.01}
chunk_size: 3
scenarios: []
