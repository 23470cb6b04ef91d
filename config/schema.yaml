$schema: "https://json-schema.org/draft/2020-12/schema"
title: longtrack configuration
description: >
  SI units unless a key names its unit.  A study is the Cartesian product of its five axes
  (speed_kmh, k_kN_m2, c_Ns_m2, Ls_m, mass); it may override track, train, imperfection,
  mass_variants_kg_m, tolerance, paper_mode and chunk_size.  Values of the paper's model that a
  config leaves out (track, train, imperfection, mass variants, paper_mode) are the paper's
  section 5 values, filled in by longtrack (longtrack.studies.config.paper_config, from
  longtrack.core.model).  Solver, load and foundation names are those registered in the library
  (longtrack.SOLVERS, LOADS, FOUNDATIONS), checked after this schema.
type: object
additionalProperties: false
$defs:
  positive: {type: number, exclusiveMinimum: 0}
  nonnegative: {type: number, minimum: 0}
  track:
    type: object
    additionalProperties: false
    properties:
      E_Pa: {$ref: "#/$defs/positive", description: "Young's modulus E [Pa]"}
      A_m2: {$ref: "#/$defs/positive", description: "area of the two rails A [m²]"}
  train:
    type: object
    additionalProperties: false
    properties:
      length_m: {$ref: "#/$defs/positive", description: "train length 2 l_t [m]"}
      q0_N_m: {$ref: "#/$defs/nonnegative", description: "vertical load q0 [N/m]"}
      mu: {$ref: "#/$defs/nonnegative", description: "longitudinal factor (eq. 1)"}
  imperfection:
    type: object
    additionalProperties: false
    properties:
      amplitude_m: {$ref: "#/$defs/nonnegative", description: "s0 per rail [m]"}
      contact_stiffness_N_m: {$ref: "#/$defs/nonnegative", description: "k_c [N/m]"}
      mu_v: {$ref: "#/$defs/nonnegative", description: "factor of the varying load (eq. 2)"}
  vehicle:
    type: object
    additionalProperties: false
    description: "the wheel chain of load_law wheel_track, per wheel (typical values unless given)"
    properties:
      unsprung_mass_kg: {$ref: "#/$defs/positive", description: "unsprung mass M_w per wheel [kg]"}
      primary_stiffness_N_m: {$ref: "#/$defs/positive", description: "primary suspension k_1 per wheel [N/m]"}
      primary_damping_Ns_m: {$ref: "#/$defs/nonnegative", description: "primary suspension c_1 per wheel [N·s/m]"}
      bogie_mass_kg: {$ref: "#/$defs/positive", description: "bogie frame share M_b per wheel [kg]"}
      secondary_stiffness_N_m: {$ref: "#/$defs/positive", description: "secondary suspension k_2 per wheel [N/m]"}
      secondary_damping_Ns_m: {$ref: "#/$defs/nonnegative", description: "secondary suspension c_2 per wheel [N·s/m]"}
      body_mass_kg: {$ref: "#/$defs/positive", description: "car body share M_c per wheel [kg]"}
      contact_stiffness_N_m: {$ref: "#/$defs/positive", description: "linearised Hertz contact stiffness k_H [N/m]"}
  track_vertical:
    type: object
    additionalProperties: false
    description: "the rail and its support of load_law wheel_track, per rail (typical values unless given)"
    properties:
      rail_EI_Nm2: {$ref: "#/$defs/positive", description: "bending stiffness EI of one rail [N·m²]"}
      rail_mass_kg_m: {$ref: "#/$defs/positive", description: "mass of one rail m_r [kg/m]"}
      sleeper_spacing_m: {$ref: "#/$defs/positive", description: "sleeper spacing d [m]"}
      pad_stiffness_N_m: {$ref: "#/$defs/positive", description: "rail pad k_p [N/m]"}
      pad_damping_Ns_m: {$ref: "#/$defs/nonnegative", description: "rail pad c_p [N·s/m]"}
      sleeper_mass_kg: {$ref: "#/$defs/positive", description: "half a sleeper m_s [kg]"}
      ballast_stiffness_N_m: {$ref: "#/$defs/positive", description: "ballast k_b under half a sleeper [N/m]"}
      ballast_damping_Ns_m: {$ref: "#/$defs/nonnegative", description: "ballast c_b under half a sleeper [N·s/m]"}
  load_law:
    default: contact_spring
    description: "a registered law of the varying load: contact_spring, wheel_track"
    oneOf:
      - {type: string}
      - {type: array, minItems: 1, items: {type: string}}
  mass_variants:
    type: object
    minProperties: 1
    additionalProperties: {$ref: "#/$defs/positive"}
    description: "named masses per length m [kg/m]"
  paper_mode:
    type: object
    additionalProperties: false
    properties:
      period_m: {$ref: "#/$defs/positive"}
      modes: {type: integer, minimum: 1, maximum: 131072}
  resistance:
    type: object
    additionalProperties: false
    description: "the track's longitudinal resistance as UIC 774-3 defines it"
    properties:
      elastic_limit_m: {$ref: "#/$defs/positive", description: "elastic limit u0 [m] (default 0.002): rows with max|u| above it are beyond the linear model"}
  fastening:
    type: object
    additionalProperties: false
    description: "the two-layer track (foundation two_layer): rail on fastenings on a sleeper layer on the ballast (k, c); per metre of track, both rails"
    properties:
      stiffness_N_m2: {$ref: "#/$defs/positive", description: "fastenings' longitudinal stiffness k_f [N/m²] (default 6.67e7: 20 kN/mm per rail seat every 0.6 m)"}
      damping_Ns_m2: {$ref: "#/$defs/nonnegative", description: "fastenings' longitudinal damping c_f [N·s/m²] (default 2e4)"}
      sleeper_layer_mass_kg_m: {$ref: "#/$defs/positive", description: "sleeper layer's mass m_s [kg/m], part of the mass variant's m (default 533.3: 320 kg every 0.6 m)"}
  loaded_track:
    type: object
    additionalProperties: false
    description: "foundation under the train (foundation loaded_unloaded or bilinear); each value defaults to the study's unloaded k, c"
    properties:
      k_kN_m2: {$ref: "#/$defs/positive", description: "loaded-track stiffness k_L [kN/m²]"}
      c_Ns_m2: {$ref: "#/$defs/nonnegative", description: "loaded-track damping c_L [N·s/m²]"}
  tolerance: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.1}
  time_domain_solver:
    type: object
    additionalProperties: false
    description: "the nonlinear solver's passage of the train in the time domain (varying load on the bilinear track)"
    properties:
      travel_m: {type: number, exclusiveMinimum: 0, maximum: 5000, description: "how far the train runs over the track [m]; at least its length + 300 m (the residual creep is read there)"}
      dx_m: {type: number, minimum: 0.05, maximum: 5, description: "grid spacing [m] (the estimate compares it with twice it)"}
  nonlinear_solver:
    type: object
    additionalProperties: false
    description: "how the nonlinear solver solves the varying load on the bilinear track"
    properties:
      method: {enum: [periodic, time_domain], description: "periodic: its periodic steady state in the moving frame; time_domain: a passage of the train over time_domain.travel_m (the independent reference)"}
      phases: {enum: [32, 64, 128, 256, 512], description: "the periodic state's samples per load period of a material point's history (on phases/4 grid points per L_s; the estimate compares it with half as many)"}
  error_bound:
    type: number
    exclusiveMinimum: 0
    maximum: 1
    description: "largest error estimate of a fixed discretisation (paper mode) whose case is still ok"
  chunk_size: {type: integer, minimum: 1, maximum: 10000000}
  range:
    description: "{start, stop, num} (num values from start to stop) or {start, stop, step} (start, start + step, ... up to stop)"
    type: object
    additionalProperties: false
    required: [start, stop]
    properties:
      start: {type: number}
      stop: {type: number}
      num: {type: integer, minimum: 1}
      step: {type: number, exclusiveMinimum: 0}
    oneOf: [{required: [num]}, {required: [step]}]
  positive_axis:
    description: "a list of numbers > 0, or {start, stop, num} or {start, stop, step} with start, stop > 0"
    oneOf:
      - {type: array, minItems: 1, items: {$ref: "#/$defs/positive"}}
      - allOf: [{$ref: "#/$defs/range"},
                {properties: {start: {exclusiveMinimum: 0}, stop: {exclusiveMinimum: 0}}}]
  nonnegative_axis:
    description: "a list of numbers >= 0, or {start, stop, num} or {start, stop, step} with start, stop >= 0"
    oneOf:
      - {type: array, minItems: 1, items: {$ref: "#/$defs/nonnegative"}}
      - allOf: [{$ref: "#/$defs/range"},
                {properties: {start: {minimum: 0}, stop: {minimum: 0}}}]
  study:
    type: object
    additionalProperties: false
    required: [speed_kmh, k_kN_m2, c_Ns_m2, Ls_m, mass]
    properties:
      speed_kmh: {$ref: "#/$defs/nonnegative_axis", description: "train speed v [km/h]"}
      k_kN_m2: {$ref: "#/$defs/positive_axis", description: "foundation stiffness k [kN/m²]"}
      c_Ns_m2: {$ref: "#/$defs/nonnegative_axis", description: "foundation damping c [N·s/m²]"}
      Ls_m: {$ref: "#/$defs/positive_axis", description: "imperfection length L_s [m]"}
      mass: {type: array, minItems: 1, items: {type: string}, description: "mass variant names"}
      kf_N_m2: {$ref: "#/$defs/positive_axis", description: "fastenings' stiffness k_f [N/m²] (foundation two_layer; default: fastening.stiffness_N_m2)"}
      ms_kg_m: {$ref: "#/$defs/positive_axis", description: "sleeper layer's mass m_s [kg/m] (foundation two_layer; default: fastening.sleeper_layer_mass_kg_m)"}
      fastening: {$ref: "#/$defs/fastening"}
      solver: {type: string, default: closed, description: "a registered solver, nonlinear for the bilinear foundation: closed, spectral, paper, nonlinear"}
      time_domain: {$ref: "#/$defs/time_domain_solver"}
      nonlinear: {$ref: "#/$defs/nonlinear_solver"}
      load:
        default: uniform
        description: "a registered load model over the train: uniform, axles, axles_phased, distributed_phased"
        oneOf:
          - {type: string}
          - {type: array, minItems: 1, items: {type: string}}
      foundation: {type: string, default: uniform, description: "a registered foundation model: uniform, loaded_unloaded, bilinear, two_layer"}
      load_law: {$ref: "#/$defs/load_law"}
      vehicle: {$ref: "#/$defs/vehicle"}
      track_vertical: {$ref: "#/$defs/track_vertical"}
      loaded_track: {$ref: "#/$defs/loaded_track"}
      resistance: {$ref: "#/$defs/resistance"}
      axle_positions_m:
        type: array
        minItems: 1
        items: {type: number}
        description: "axle positions [m] in the moving frame (train centre 0, + ahead) for the axle loads; default: the assumed EMU-250 layout"
      spectral_paper_mode: {type: boolean, default: false, description: "spectral with the paper's fixed period and modes"}
      profiles: {type: boolean, default: false, description: "rule all also writes the study's per-case profiles"}
      profile_xi_m: {$ref: "#/$defs/range", description: "xi grid of the profiles [m]"}
      default: {type: boolean, default: true, description: "built by rule all"}
      track: {$ref: "#/$defs/track"}
      train: {$ref: "#/$defs/train"}
      imperfection: {$ref: "#/$defs/imperfection"}
      mass_variants_kg_m: {$ref: "#/$defs/mass_variants"}
      tolerance: {$ref: "#/$defs/tolerance"}
      error_bound: {$ref: "#/$defs/error_bound"}
      paper_mode: {$ref: "#/$defs/paper_mode"}
      chunk_size: {$ref: "#/$defs/chunk_size"}
  bridge_study:
    type: object
    additionalProperties: false
    description: >
      Track–bridge cases of UIC 774-3's staged analysis (longtrack.studies.bridges): one deck
      between two embankments, the Cartesian product of its axes, each bridge with its
      envelopes, their error estimates and the code's checks.
    required: [deck_length_m]
    properties:
      default: {type: boolean, default: true, description: "built by `make report` (rule all)"}
      deck_length_m: {$ref: "#/$defs/positive_axis", description: "deck length L_d [m], 1–1000"}
      bearing_stiffness_N_m: {$ref: "#/$defs/positive_axis", default: [6.0e+8], description: "fixed bearing's stiffness K with its pier [N/m]"}
      deck_dT_K: {type: array, minItems: 1, items: {type: number, minimum: -100, maximum: 100}, default: [35.0], description: "deck temperature change ΔT_d [K]"}
      rail_dT_K: {type: array, minItems: 1, items: {type: number, minimum: -100, maximum: 100}, default: [0.0], description: "rail temperature change ΔT_r [K]"}
      braking_N_m: {$ref: "#/$defs/positive_axis", default: [20000.0], description: "braking load over the train [N/m] (EN 1991-2: 20 kN/m, at most 6000 kN)"}
      resistance:
        type: array
        minItems: 1
        items: {enum: [ballasted, frozen, slab]}
        default: [ballasted]
        description: "the track's resistance presets (ballasted 20/60 kN/m at 2 mm; frozen, slab 40/60 kN/m at 0.5 mm)"
      deck_EA_N: {type: number, exclusiveMinimum: 0, default: 1.554e+11, description: "deck E_d·A_d [N] (steel, 0.74 m²)"}
      deck_alpha_per_K: {type: number, exclusiveMinimum: 0, maximum: 1.0e-4, default: 1.2e-5, description: "deck expansion coefficient α_d [1/K]"}
      fixed_bearing: {enum: [left, right, both, none], default: left, description: "which end the fixed bearing holds (none: movable bearings only, the deck held by the track alone)"}
      deck_count: {type: integer, minimum: 1, maximum: 20, default: 1, description: "that many such decks in a row, each on its own bearings"}
      expansion_devices: {enum: [none, left, right, both], default: none, description: "rail expansion devices at the deck's ends (the rail cut there)"}
      expansion_device_stiffness_N_m: {type: number, minimum: 0, maximum: 1.0e+15, default: 0.0, description: "each device's longitudinal stiffness k_d between the rail's ends [N/m] (0: free ends)"}
      train_length_m: {type: number, exclusiveMinimum: 0, maximum: 1000, default: 300.0, description: "train length L_t [m]"}
      embankment_m: {type: number, minimum: 100, maximum: 5000, default: 300.0, description: "each embankment's length [m], at least the train's"}
      spacing_m: {type: number, minimum: 0.05, maximum: 5, default: 0.5, description: "element length [m] (the estimates compare twice it)"}
      position_step_m: {type: number, exclusiveMinimum: 0, maximum: 5, default: 5.0, description: "the train's head every this many metres (UIC 774-3: at most 5)"}
      tolerance: {type: number, exclusiveMinimum: 0, maximum: 0.5, default: 0.05, description: "largest estimate, relative to its group's largest value, of an ok row"}
      chunk_size: {type: integer, minimum: 1, maximum: 100000, default: 50, description: "bridges per job (each about a second on one core): a grid of thousands runs in chunks on 2 cores or a cluster, merged into one table"}
  irregularity_study:
    type: object
    additionalProperties: false
    description: >
      RMS response to random vertical profiles: the Cartesian product of speed, k, c, mass, load
      and band, each row for every spectrum (longtrack.irregularity).
    required: [speed_kmh, k_kN_m2, c_Ns_m2, mass]
    properties:
      speed_kmh: {$ref: "#/$defs/positive_axis", description: "train speed v [km/h]"}
      k_kN_m2: {$ref: "#/$defs/positive_axis", description: "foundation stiffness k [kN/m²]"}
      c_Ns_m2: {$ref: "#/$defs/nonnegative_axis", description: "foundation damping c [N·s/m²]"}
      mass: {type: array, minItems: 1, items: {type: string}, description: "mass variant names"}
      load:
        default: axles_phased
        description: "load models whose points meet the profile at their own phase: axles_phased, distributed_phased"
        oneOf:
          - {type: string}
          - {type: array, minItems: 1, items: {type: string}}
      axle_positions_m:
        type: array
        minItems: 1
        items: {type: number}
        description: "axle positions [m] in the moving frame (train centre 0, + ahead); default: the assumed EMU-250 layout"
      spectrum:
        type: array
        minItems: 1
        items: {type: string}
        description: "registered spectra (longtrack.SPECTRA): german_low, german_high, fra_1 ... fra_6; default: all"
      band:
        type: array
        minItems: 1
        items: {enum: [D1, D2, short]}
        default: [D1, D2, short]
        description: "wavelength bands: EN 13848 D1 3-25 m, D2 25-70 m, short = short_wave_band_m"
      short_wave_band_m:
        type: array
        minItems: 2
        maxItems: 2
        items: {$ref: "#/$defs/positive"}
        default: [0.3, 3.0]
        description: "[shortest, longest] wavelength of the band 'short' [m]"
      load_law: {$ref: "#/$defs/load_law"}
      vehicle: {$ref: "#/$defs/vehicle"}
      track_vertical: {$ref: "#/$defs/track_vertical"}
      peak_factor: {$ref: "#/$defs/positive", default: 3.0, description: "stated peak = peak_factor x RMS"}
      tolerance: {$ref: "#/$defs/tolerance", default: 1.0e-3, description: "relative tolerance of the RMS maxima"}
      default: {type: boolean, default: true, description: "built by rule all"}
      track: {$ref: "#/$defs/track"}
      train: {$ref: "#/$defs/train"}
      imperfection: {$ref: "#/$defs/imperfection"}
      mass_variants_kg_m: {$ref: "#/$defs/mass_variants"}
properties:
  track: {$ref: "#/$defs/track"}
  resistance: {$ref: "#/$defs/resistance"}
  loaded_track: {$ref: "#/$defs/loaded_track"}
  mass_variants_kg_m: {$ref: "#/$defs/mass_variants"}
  train: {$ref: "#/$defs/train"}
  imperfection: {$ref: "#/$defs/imperfection"}
  vehicle: {$ref: "#/$defs/vehicle"}
  track_vertical: {$ref: "#/$defs/track_vertical"}
  fastening: {$ref: "#/$defs/fastening"}
  solver:
    type: object
    additionalProperties: false
    default: {}
    properties:
      tolerance: {$ref: "#/$defs/tolerance", default: 1.0e-4}
      error_bound: {$ref: "#/$defs/error_bound", default: 0.1}
      paper_mode: {$ref: "#/$defs/paper_mode"}
      time_domain: {$ref: "#/$defs/time_domain_solver"}
      nonlinear: {$ref: "#/$defs/nonlinear_solver"}
  chunk_size: {$ref: "#/$defs/chunk_size", default: 20000}
  max_cases: {type: integer, minimum: 1, default: 1000000000, description: "largest number of cases a study may have"}
  max_profile_points: {type: integer, minimum: 1, default: 10000000, description: "largest number of rows (cases x points) of a study's profiles"}
  strict: {type: boolean, default: false, description: "a case with no steady state fails the run"}
  report:
    type: object
    default: {}
    additionalProperties: {type: string}
    description: >
      role -> study name: which study plays which part of the report (roles: fig1, fig2,
      fig2_paper_method, critical_speed, fig2_bounds, map, axles, axles_phased, distributed_phased, loaded_unloaded, bilinear, fig2_wheel_track, map_wheel_track, fig2_two_layer, map_two_layer, kf_map_two_layer; rms, an irregularity study; longtrack.studies.roles).  A role not
      named here is played by the study of the same name, if there is one.
  studies:
    type: object
    minProperties: 1
    propertyNames: {pattern: "^[A-Za-z][A-Za-z0-9_]*$"}
    additionalProperties: {$ref: "#/$defs/study"}
  fig2_bilinear:
    type: object
    default: {}
    additionalProperties: false
    description: "the Fig. 2 peak cases on the bilinear track: their periodic state and the passages in the time domain approaching it (rule fig2_bilinear)"
    properties:
      travel_m:
        type: array
        minItems: 1
        maxItems: 8
        items: {type: number, exclusiveMinimum: 0, maximum: 5000}
        default: [200.0, 600.0, 1200.0]
        description: "how far the train runs [m]; the slip builds up with it"
      dx_m: {type: number, minimum: 0.05, maximum: 5, default: 1.0, description: "grid spacing of the passages [m]"}
      phases: {enum: [32, 64, 128, 256, 512], default: 64, description: "the periodic state's samples per load period"}
  cancellation:
    type: object
    default: {}
    additionalProperties: false
    description: "the cancellation map (experiment cancellation): each axle at its own phase against the same axles in phase, over the bogie geometry in imperfection lengths, at the Fig. 2 study's lightest damping and L_s = 0.75 m"
    properties:
      wheelbase_over_Ls: {$ref: "#/$defs/positive_axis", default: {start: 0.5, stop: 8.0, step: 0.25}, description: "the bogie wheelbase a over L_s [-]"}
      pivot_over_Ls: {$ref: "#/$defs/positive_axis", default: {start: 20.0, stop: 32.0, step: 0.5}, description: "the bogie pivot spacing b over L_s [-]"}
  convergence:
    type: object
    default: {}
    additionalProperties: false
    description: "the error of the paper's discretisation at the Fig. 2 peak L_s (experiment convergence)"
    properties:
      periods_m:
        type: array
        minItems: 1
        maxItems: 40
        items: {type: number, minimum: 10, maximum: 10000}
        default: [300, 400, 500, 600, 780, 1000, 1500, 2000, 3000, 5000, 8000]
        description: "periods λ [m], each at the paper's mode density (1000 modes per 780 m)"
      modes:
        type: array
        minItems: 1
        maxItems: 40
        items: {type: integer, minimum: 1, maximum: 16000}
        default: [125, 250, 500, 1000, 2000, 4000, 8000]
        description: "numbers of modes n at the paper's λ = 780 m"
  bridges:
    type: object
    default: {}
    propertyNames: {pattern: "^[A-Za-z][A-Za-z0-9_]*$"}
    additionalProperties: {$ref: "#/$defs/bridge_study"}
    description: "track–bridge studies (UIC 774-3, #34); results/bridges/<name>.parquet"
  irregularity:
    type: object
    default: {}
    propertyNames: {pattern: "^[A-Za-z][A-Za-z0-9_]*$"}
    additionalProperties: {$ref: "#/$defs/irregularity_study"}
    description: "RMS studies under random track irregularity; results/irregularity/<name>.parquet"
required: [studies]
