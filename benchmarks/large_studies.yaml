# Extra studies for benchmarks/bench_pipeline.py (passed with --configfile; not built by rule all):
# bigrid scaled to 10^7 cases (end to end on 2 cores) and to 10^8 cases (planned only, on SLURM).
studies:
  bigrid_1e7:
    speed_kmh: {start: 10, stop: 300, num: 50}
    k_kN_m2: {start: 4000, stop: 6000, num: 5}
    c_Ns_m2: {start: 9033, stop: 75000, num: 8}
    Ls_m: {start: 0.3, stop: 1.2, num: 2500}
    mass: [rails_and_sleepers, rails_only]
    chunk_size: 250000
    default: false
  bigrid_1e8:
    speed_kmh: {start: 10, stop: 300, num: 500}
    k_kN_m2: {start: 4000, stop: 6000, num: 5}
    c_Ns_m2: {start: 9033, stop: 75000, num: 8}
    Ls_m: {start: 0.3, stop: 1.2, num: 2500}
    mass: [rails_and_sleepers, rails_only]
    default: false
  # 100 cases on the code's bilinear track through the nonlinear solver (time domain), and the
  # same 100 cases on the linear loaded/unloaded track (closed form): benchmarks/bench_bilinear.py
  bilinear_100:
    speed_kmh: [60]
    k_kN_m2: [10000]
    c_Ns_m2: [9033, 75000]
    Ls_m: {start: 0.3, stop: 1.2, num: 50}
    mass: [rails_and_sleepers]
    solver: nonlinear
    foundation: bilinear
    loaded_track: {k_kN_m2: 30000}
    nonlinear: {method: time_domain}   # as measured before the periodic state (#18)
    time_domain: {travel_m: 500, dx_m: 0.5}
    chunk_size: 5
    default: false
  bilinear_100_periodic:   # the same 100 cases by the periodic state (the default since #20)
    speed_kmh: [60]
    k_kN_m2: [10000]
    c_Ns_m2: [9033, 75000]
    Ls_m: {start: 0.3, stop: 1.2, num: 50}
    mass: [rails_and_sleepers]
    solver: nonlinear
    foundation: bilinear
    loaded_track: {k_kN_m2: 30000}
    chunk_size: 5
    default: false
  # 10^4 cases on the code's bilinear track by the periodic state: 5 speeds x 2 k x 4 c x
  # 125 L_s x 2 loads (benchmarks/bench_bilinear.py --grid)
  bilinear_1e4:
    speed_kmh: [40, 60, 80, 100, 120]
    k_kN_m2: [6000, 10000]
    c_Ns_m2: [9033, 20000, 40000, 75000]
    Ls_m: {start: 0.3, stop: 1.2, num: 125}
    mass: [rails_and_sleepers]
    load: [uniform, axles_phased]
    solver: nonlinear
    foundation: bilinear
    loaded_track: {k_kN_m2: 30000}
    chunk_size: 250
    default: false
  loaded_unloaded_100:
    speed_kmh: [60]
    k_kN_m2: [10000]
    c_Ns_m2: [9033, 75000]
    Ls_m: {start: 0.3, stop: 1.2, num: 50}
    mass: [rails_and_sleepers]
    foundation: loaded_unloaded
    loaded_track: {k_kN_m2: 30000}
    chunk_size: 5
    default: false
