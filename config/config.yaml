# longtrack configuration: the paper's section 5 example (Czyczuła & Chudyba 2018).
# SI units unless a key names its unit (speed_kmh, k_kN_m2, ...).  Validated against schema.yaml.
# The paper's model values are the defaults and are not repeated here (they live in
# longtrack.core.model): 60E1 rails E_Pa 2.1e+11, A_m2 0.015374; mass variants rails_and_sleepers
# 653.3 and rails_only 120 kg/m; EMU-250 train length_m 185, q0_N_m 24220, mu 0.2
# (theta0 = mu q0, eq. 1); imperfection amplitude_m 1e-5, contact_stiffness_N_m 1.2e+9,
# mu_v 0.2 (dtheta = mu_v 2 s0 k_c, eqs. 2-3); solver paper_mode period_m 780, modes 1000.
# Override any of them here, e.g. `train: {length_m: 200.0}`, or per study.
solver: {tolerance: 1.0e-4}
chunk_size: 20000          # cases per job
strict: false              # true: a case without a steady state fails the run
# report: {fig2: my_fig2}  # which study plays which part of the report (default: same name)

studies:
  fig1:                    # Fig. 1: distribution of displacement, v = 200 km/h, k = 6000 kN/m²
    speed_kmh: [200]
    k_kN_m2: [6000]
    c_Ns_m2: [9033]        # not stated in the paper: lower end of its range
    Ls_m: [0.75]           # not stated in the paper: the Fig. 2 peak length
    mass: [rails_and_sleepers]
    solver: closed
    profiles: true
    profile_xi_m: {start: -390.0, stop: 390.0, step: 0.1}   # the paper's 0-780 m window
    default: true
  fig2:                    # Fig. 2: max displacement against imperfection length
    speed_kmh: [60]
    k_kN_m2: [6000]
    c_Ns_m2: [9033, 75000]
    Ls_m: {start: 0.3, stop: 1.2, num: 91}
    mass: [rails_and_sleepers, rails_only]
    solver: closed
    profiles: false
    default: true
  fig2_paper_method:       # Fig. 2 by the paper's Fourier method (lambda = 780 m, n = 1000)
    speed_kmh: [60]
    k_kN_m2: [6000]
    c_Ns_m2: [9033, 75000]
    Ls_m: {start: 0.3, stop: 1.2, num: 91}
    mass: [rails_and_sleepers, rails_only]
    solver: spectral       # identical to the paper's 4x4 systems at equal period and modes
    spectral_paper_mode: true
    default: true
  critical_speed:          # dynamic factor of the constant load, undamped, up to 300 km/h
    speed_kmh: {start: 0, stop: 300, step: 5}
    k_kN_m2: [4000, 6000]
    c_Ns_m2: [0]
    Ls_m: [1.0]
    mass: [rails_and_sleepers, rails_only]
    solver: closed
    default: true
  grid:                    # a moderate grid over the paper's ranges
    speed_kmh: {start: 10, stop: 300, num: 30}
    k_kN_m2: [4000, 5000, 6000]
    c_Ns_m2: [9033, 30000, 75000]
    Ls_m: {start: 0.3, stop: 1.2, num: 19}
    mass: [rails_and_sleepers, rails_only]
    solver: closed
    default: true
  fig2_bounds:             # where does the Fig. 2 peak go over the paper's c range?
    speed_kmh: [60]
    k_kN_m2: [4000, 6000]
    c_Ns_m2: {start: 9033, stop: 75000, num: 34}
    Ls_m: {start: 0.3, stop: 1.2, num: 181}
    mass: [rails_and_sleepers, rails_only]
    solver: closed
    default: true
  map:                     # beyond the paper: (v, L_s) maps
    speed_kmh: {start: 10, stop: 300, num: 59}
    k_kN_m2: [6000]
    c_Ns_m2: [9033]
    Ls_m: {start: 0.3, stop: 1.2, num: 91}
    mass: [rails_and_sleepers, rails_only]
    solver: closed
    default: true
  axles:                   # beyond the paper: 28 axle loads instead of a uniform load
    speed_kmh: [60]
    k_kN_m2: [6000]
    c_Ns_m2: [9033, 75000]
    Ls_m: {start: 0.3, stop: 1.2, num: 91}
    mass: [rails_and_sleepers, rails_only]
    solver: closed
    load: axles
    default: true
  axles_phased:            # beyond the paper: each axle meets the imperfection at its own phase
    speed_kmh: [60]
    k_kN_m2: [6000]
    c_Ns_m2: [9033, 75000]
    Ls_m: {start: 0.3, stop: 1.2, num: 91}
    mass: [rails_and_sleepers, rails_only]
    solver: closed
    load: axles_phased
    default: true
  fig2_two_layer:          # beyond the paper: Fig. 2 on the track as two layers (rail on fastenings on sleepers on ballast)
    speed_kmh: [60]
    k_kN_m2: [6000]
    c_Ns_m2: [9033, 75000]
    Ls_m: {start: 0.3, stop: 1.2, num: 91}
    mass: [rails_and_sleepers]   # split: rails 120 kg/m, sleepers fastening.sleeper_layer_mass_kg_m
    solver: closed
    foundation: two_layer
    default: true
  map_two_layer:           # the one-layer map's error against two layers, on points of the map
    speed_kmh: {start: 10, stop: 290, step: 20}
    k_kN_m2: [6000]
    c_Ns_m2: [9033]
    Ls_m: {start: 0.3, stop: 1.2, num: 31}
    mass: [rails_and_sleepers]
    solver: closed
    foundation: two_layer
    default: true
  kf_map_two_layer:        # the one-layer Fig. 2 error against two layers over the fastening stiffness
    speed_kmh: [60]
    k_kN_m2: [6000]
    c_Ns_m2: [9033]
    Ls_m: {start: 0.3, stop: 1.2, num: 31}
    mass: [rails_and_sleepers]
    kf_N_m2: [1.0e+7, 2.0e+7, 5.0e+7, 1.0e+8, 2.0e+8, 5.0e+8, 1.0e+9, 2.0e+9, 5.0e+9, 1.0e+10]
    solver: closed
    foundation: two_layer
    default: true
  distributed_phased:      # beyond the paper: the uniform load, each point at its own phase
    speed_kmh: [60]
    k_kN_m2: [6000]
    c_Ns_m2: [9033, 75000]
    Ls_m: {start: 0.3, stop: 1.2, num: 91}
    mass: [rails_and_sleepers, rails_only]
    solver: closed
    load: distributed_phased
    default: true
  loaded_unloaded:         # beyond the paper: UIC 774-3's elastic slopes, 20 and 60 kN/m over 2 mm
    speed_kmh: [60]
    k_kN_m2: [10000]       # unloaded track, outside the train
    c_Ns_m2: [9033, 75000] # the same under the train (the code gives no damping)
    Ls_m: {start: 0.3, stop: 1.2, num: 91}
    mass: [rails_and_sleepers, rails_only]
    solver: closed
    foundation: loaded_unloaded
    loaded_track: {k_kN_m2: 30000}
    default: true
  bilinear:                # beyond the paper: the loaded_unloaded cases around its peak on the
    speed_kmh: [60]        # code's bilinear ballast (slips at 20 kN/m outside, 60 kN/m under the
    k_kN_m2: [10000]       # train, u0 2 mm); the varying load's periodic state, over the train
    c_Ns_m2: [9033, 75000] # and on the axles, each at its own phase
    Ls_m: {start: 0.42, stop: 0.54, num: 7}
    mass: [rails_and_sleepers]
    load: [uniform, axles_phased]
    solver: nonlinear
    foundation: bilinear
    loaded_track: {k_kN_m2: 30000}
    nonlinear: {method: periodic, phases: 64}   # time_domain: a passage (time_domain: travel_m)
    chunk_size: 14         # about a second per case: two jobs share the two cores
    default: true
  fig2_wheel_track:        # beyond the paper: Fig. 2 with the varying load a real wheel on a
    speed_kmh: [60]        # real track makes (vertical wheel-track interaction, typical vehicle
    k_kN_m2: [6000]        # and track of vehicle:, track_vertical:) instead of eq. (3)
    c_Ns_m2: [9033, 75000]
    Ls_m: {start: 0.3, stop: 1.2, num: 91}
    mass: [rails_and_sleepers, rails_only]
    solver: closed
    load_law: wheel_track
    default: true
  map_wheel_track:         # beyond the paper: where is the varying part significant under the
    speed_kmh: {start: 10, stop: 300, step: 10}   # wheel-track law? corrugation to long waves
    k_kN_m2: [6000]
    c_Ns_m2: [9033]
    Ls_m: [0.05, 0.1, 0.15, 0.2, 0.3, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0, 5.0, 8.0, 12.0, 20.0]
    mass: [rails_and_sleepers]
    solver: closed
    load_law: wheel_track
    default: true
  bigrid:                  # 10^6 cases over the paper's ranges, summaries only (benchmark)
    speed_kmh: {start: 10, stop: 300, num: 50}
    k_kN_m2: {start: 4000, stop: 6000, num: 5}
    c_Ns_m2: {start: 9033, stop: 75000, num: 8}
    Ls_m: {start: 0.3, stop: 1.2, num: 250}
    mass: [rails_and_sleepers, rails_only]
    solver: closed
    chunk_size: 50000      # 20 jobs: job start-up < 5 % of the work, both cores busy
    default: false

# Random vertical track irregularity (beyond the paper): RMS of displacement and rail force
# over the train, each wheel at its own phase, for every registered spectrum (German low/high,
# FRA classes 1-6) in the EN 13848 bands D1 (3-25 m), D2 (25-70 m) and a short-wave band.
irregularity:
  rms:
    speed_kmh: {start: 60, stop: 300, step: 30}
    k_kN_m2: [6000]
    c_Ns_m2: [9033]
    mass: [rails_and_sleepers]
    load: axles_phased
    load_law: [contact_spring, wheel_track]   # the paper's eq. (3), and a real wheel on a real track
    band: [D1, D2, short]
    short_wave_band_m: [0.3, 3.0]   # the paper's L_s range reaches down to 0.3 m

# Track–bridge interaction as UIC 774-3 computes it (#34): one steel deck between two
# embankments, the temperature stage and a braking train at every position in both
# directions; the report's section "Track–bridge interaction" (role track_bridge).
bridges:
  track_bridge:
    deck_length_m: [30, 60, 90, 120]
    bearing_stiffness_N_m: [3.0e+8, 1.2e+9]
    deck_dT_K: [35]
    spacing_m: 1.0        # elements [m]; the estimates compare 2 m
