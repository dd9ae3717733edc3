# Lifetime extremes and fatigue (issue 12): a year of two-way truck traffic (250 weekdays of
# about 2000 trucks a day in each direction, free flow) over a 20 m simply supported span and a
# 2 x 30 m continuous girder, whose pier station gives the hogging moment.  Each day's static
# maxima come from the influence lines; each day's critical events (the 3 largest static
# peaks at every station and response) and 2 fatigue events are solved with the coupled
# engine on roads of classes A and B; GEV/GPD return levels at 75, 100 and 1000 years, the
# assessment dynamic ratio and the dynamic fatigue factor (EN 1993-1-9 detail category 71).
# Beside it, a small Monte Carlo DAF study of the same traffic (30 events per bridge).
#   snakemake --cores 2 --configfile config/studies/lifetime.yaml      (7 minutes on 2 cores)
study: lifetime
seed: 1975
bridges:
  - name: ss20                      # f1 = 5.1 Hz
    spans: [20.0]
    flexural_rigidity: 2.0e10       # [N m^2]
    mass_per_length: 1.2e4          # [kg/m]
    modes: 8
    damping_ratio: 0.02
    stations: [10.0]
  - name: girder2x30                # f1 = 3.2 Hz; the pier at x = 30 m carries the hogging moment
    spans: [30.0, 30.0]
    flexural_rigidity: 6.0e10
    mass_per_length: 1.6e4
    modes: 12
    damping_ratio: 0.02
    stations: [12.0, 30.0]
traffic:
  - name: trucks                    # M2-M7 trucks, one lane each way, each between empty and legal weight
    sampler:
      n_vehicles: 60                # the Monte Carlo study's stream; the lifetime draws days instead
      classes: {M2: 1, M3: 1, M4: 1, M5: 1, M6: 1, M7: 1}
      lanes: [{lane: 0, direction: 1}, {lane: 1, direction: -1}]
      # clear gaps with a mean of 850 m at about 21 m/s: some 2000 trucks a day in each lane
      spacing: {distribution: gamma, shape: 1.5, mean: 850.0}
      speed: {distribution: uniform, min: 16.67, max: 25.0}     # 60-90 km/h
    events: {method: presence}
road_classes: [A, B]
events_per_bridge: 30
lead_in_length: 50.0
keep_histories: 2
solver: {method: coupled, time_step: 0.005}
lifetime:
  traffic: trucks
  duration_days: 250
  block_days: 1
  days_per_year: 250                # weekday truck traffic: the record is one year
  return_periods_years: [75, 100, 1000]
  critical_events_per_block: 3
  threshold_quantile: 0.25
  time_step: 0.02
  fatigue_events_per_block: 2
fatigue:
  detail_category: 71               # EN 1993-1-9, e.g. a transverse butt weld
  section_modulus: {ss20: 0.05, girder2x30: [0.09, 0.09]}     # [m^3]
