# Airbus A340-313 (A340-300) with 4 x CFM56-5C4.
# Schema: ros2_ws/aircraft/README.md. Units are in the key names; the loader converts to SI.
# Every block carries a `source:` note. "as published" = figure taken from the cited
# document (quoted from memory of the public edition where marked "recalled": verify
# against the revision in hand); "estimated" = how it was derived is stated.
schema_version: 1
type: a343
name: Airbus A340-300
manufacturer: Airbus
icao_type: A343
variant: A340-313, CFM56-5C4, 275 t MTOW weight variant

references:
  AC: 'Airbus, "A340-200/-300 Aircraft Characteristics - Airport and Maintenance Planning" (AC), issue Jul 30/92, revisions 19-24 (2012-2018)'
  FCOM: 'Airbus A330/A340 Flight Crew Operating Manual, vol. 3 Limitations (3.01.10/20) and vol. 1 Fuel (1.28.10); values recalled from public copies'
  AVIADDICTS: 'aviaddicts.com wiki "A340 Fuel Tanks" (FCOM-derived tank table, "exact quantities depend on aircraft mod")'
  ICAO-EEDB: 'ICAO Aircraft Engine Emissions Databank, CFM56-5C4, UID 2CM015 (as carried in OpenAP 2.6.2 data/engine/engines.csv)'
  OpenAP: 'OpenAP 2.6.2 data files (data/aircraft/a343.yml, data/dragpolar/a343.yml, data/engine/engines.csv); drag polar from Sun, Hoekstra, Ellerbroek, Transportation Research Part C 114 (2020)'
  Svoboda: 'C. Svoboda, "Turbofan engine database as a preliminary design tool", Aircraft Design 3 (2000) 17-31 (cruise thrust/SFC columns of OpenAP engines.csv)'
  Mattingly: 'J. D. Mattingly, W. H. Heiser, D. T. Pratt, "Aircraft Engine Design", 2nd ed., AIAA 2002, eq. 2.45'
  Mason: 'W. H. Mason, "Configuration Aerodynamics", Virginia Tech course notes, ch. 7 (Korn equation, Lock''s law)'
  Roskam: 'J. Roskam, "Airplane Design Part I", Table 3.6'
  BADA3: 'EUROCONTROL BADA 3 User Manual, section 3.7 (C_Tcr = 0.95)'
  Thesis: 'seed thesis ch. 3, eq. 3.38/3.41, 3.43-3.49, 3.26-3.28'

masses:
  source: 'AC sec. 2-1-1 weight variant with MTOW 275,000 kg (MRW 275,900, MLW 190,000, MZFW 178,000 kg; recalled, the later 276.5 t variant has MLW 192 t / MZFW 183 t). OEW 130,000 kg is the typical value of OpenAP a343.yml (AC revision 19 deleted OEW and payload, so no manufacturer figure)'
  oew_kg: 130000
  mzfw_kg: 178000
  mlw_kg: 190000
  mtow_kg: 275000
  mrw_kg: 275900
  zfw_cg_mac: 0.27          # typical zero-fuel CG, fraction of the MAC: estimated mid-envelope (no weight-and-balance manual at hand)

geometry:
  source: 'wing reference area 361.6 m2, span 60.30 m (AC sec. 2-2 / Jane''s); MAC 7.26 m (Airbus weight-and-balance reference chord, same in OpenAP a343.yml); sweep 29.7 deg and mean t/c 0.11 from OpenAP a343.yml'
  wing_area_m2: 361.6
  wing_span_m: 60.30
  mac_m: 7.26
  sweep_quarter_chord_deg: 29.7
  thickness_to_chord: 0.11

aerodynamics:
  clean:
    source: 'OpenAP data/dragpolar/a343.yml (cd0 0.019, e 0.799, i.e. k = 1/(pi AR e) = 0.040; Sun et al. 2020; OpenAP refers it to 363.1 m2, 0.4 % more than the Airbus reference area, neglected)'
    cd0: 0.019
    oswald_efficiency: 0.799
  compressibility:
    source: 'Korn equation with sweep and Lock''s law (Mason ch. 7) with Mason''s supercritical-section Korn factor 0.95 (the A330/A340 wing has supercritical sections); gives Mdd 0.86 at the cruise CL 0.58 against MMO 0.86 and normal cruise M0.82'
    korn_factor: 0.95
  landing_gear:
    source: 'OpenAP data/dragpolar/a343.yml `gears` (Mair & Birdsall eq. 6.1), inside Roskam Table 3.6 range 0.015-0.025'
    delta_cd0: 0.016
  speedbrake:
    source: 'estimated. Full speedbrake taken to add 0.020 to CD0 and to lower CLmax by 0.10; scales linearly with the lever 0..1'
    delta_cd0_full: 0.020
    delta_cl_max_full: -0.10
  takeoff_detents: ["1+F", "2", "3"]
  landing_detents: ["3", "FULL"]
  configurations:
    # 1-g CLmax (low Mach). Landing anchor: VREF = VLS CONF FULL = 1.23 VS1G (Airbus
    # "New VAPP calculation process", 2007) taken as 139 kt at MLW 190 t (estimated: the
    # A330/A340 FCOM auto-thrust example uses VAPP 140 kt; ICAO approach category C/D
    # boundary; verify against AC section 3-5-0 "Final approach speed") -> CLmax FULL 2.50
    # on 361.6 m2. CONF 3: VLS about 6 kt above FULL (estimated). Lower detents estimated.
    # Drag increments: Roskam Table 3.6 spread over the detents with the flap angle, plus
    # about 0.004 for the slats. Slat/flap angles and VFE: FCOM (recalled).
    - name: clean
      aliases: ["0", "CONF 0"]
      source: 'CLmax estimated (1-g, 29.7 deg sweep, high aspect ratio); VMO applies (no VFE)'
      flap_deg: 0
      slat_deg: 0
      delta_cd0: 0.0
      oswald_efficiency: 0.799
      cl_max: 1.40
    - name: "1"
      aliases: ["CONF 1"]
      source: 'slats 20 / flaps 0, VFE 240 kt (FCOM); increments estimated'
      flap_deg: 0
      slat_deg: 20
      delta_cd0: 0.004
      oswald_efficiency: 0.79
      cl_max: 1.85
      vfe_kt: 240
    - name: "1+F"
      aliases: ["CONF 1+F"]
      source: 'slats 20 / flaps 8 (take-off), VFE 215 kt (FCOM); increments estimated (Roskam take-off range)'
      flap_deg: 8
      slat_deg: 20
      delta_cd0: 0.010
      oswald_efficiency: 0.77
      cl_max: 2.05
      vfe_kt: 215
    - name: "2"
      aliases: ["CONF 2"]
      source: 'slats 24 / flaps 17, VFE 196 kt (FCOM); increments estimated'
      flap_deg: 17
      slat_deg: 24
      delta_cd0: 0.018
      oswald_efficiency: 0.75
      cl_max: 2.20
      vfe_kt: 196
    - name: "3"
      aliases: ["CONF 3"]
      source: 'slats 24 / flaps 22, VFE 186 kt (FCOM); take-off and landing; increments estimated'
      flap_deg: 22
      slat_deg: 24
      delta_cd0: 0.028
      oswald_efficiency: 0.73
      cl_max: 2.30
      vfe_kt: 186
    - name: FULL
      aliases: ["CONF FULL"]
      source: 'slats 24 / flaps 32, VFE 180 kt (FCOM); CLmax from the VREF anchor above; dCD0 inside Roskam''s landing range'
      flap_deg: 32
      slat_deg: 24
      delta_cd0: 0.060
      oswald_efficiency: 0.70
      cl_max: 2.50
      vfe_kt: 180

engines:
  source: 'ICAO-EEDB UID 2CM015 (rated thrust 151.25 kN = 34,000 lbf, bypass ratio 6.6)'
  model: CFM56-5C4
  count: 4
  bypass_ratio: 6.6
  rated_thrust_n: 151250
  thrust_lapse:
    source: 'mach_lapse 0.49 and hot_day_lapse 3.0 from Mattingly eq. 2.45; the max-cruise reference (31,582 N at M0.80, 35,000 ft, ISA) from Svoboda via OpenAP engines.csv'
    mach_lapse: 0.49
    hot_day_lapse: 3.0
    max_cruise_reference:
      mach: 0.80
      pressure_altitude_ft: 35000
      thrust_n: 31582
  ratings:
    takeoff:
      source: 'rated thrust by definition (factor 1); flat rated to ISA+15 (30 C at sea level, CFM56-5C marketing data, recalled; verify against EASA TCDS E.067)'
      thrust_factor: 1.0
      flat_rated_isa_deviation_k: 15
    max_continuous:
      source: 'estimated, 0.95 of take-off corrected thrust (thesis eq. 3.47, P = 0.98 N/Nmax)'
      thrust_factor: 0.95
      flat_rated_isa_deviation_k: 10
    max_climb:
      source: 'estimated, 0.92 of take-off corrected thrust, flat rated to ISA+10'
      thrust_factor: 0.92
      flat_rated_isa_deviation_k: 10
    max_cruise:
      source: '0.95 x max climb (BADA3 C_Tcr = 0.95) = 0.874'
      thrust_factor: 0.874
      flat_rated_isa_deviation_k: 10
  idle:
    source: 'ICAO LTO idle = 7 % of rated thrust at sea-level static (ICAO Annex 16 Vol. II); Mach lapse 0.6 estimated (flight idle about 1.8 kN at M0.82/FL370, OpenAP descent idle 1.7 kN)'
    thrust_fraction: 0.07
    mach_lapse: 0.6
  fuel_flow:
    source: 'ICAO-EEDB UID 2CM015 fuel flows at 7/30/85/100 % rated thrust (sea-level static); cruise TSFC 15.4 g/(kN s) (0.544 lb/lbf/h) at M0.80, 35,000 ft, 31,582 N from Svoboda via OpenAP engines.csv. fuel_flow_factor 1.04 (estimated) scales the fitted model from a new, bare test-bed engine to an installed in-service one: customer bleed and power offtake (about 2 %) plus in-service deterioration (about 2 %), the size of a typical FMS performance factor'
    icao_thrust_fraction: [0.07, 0.30, 0.85, 1.00]
    icao_fuel_flow_kg_s: [0.124, 0.386, 1.195, 1.456]
    cruise_reference:
      mach: 0.80
      pressure_altitude_ft: 35000
      thrust_n: 31582
      tsfc_g_per_kn_s: 15.4
    fuel_flow_factor: 1.04

limits:
  source: 'FCOM 3.01.20 (recalled) VMO 330 kt / MMO 0.86 (same in OpenAP a343.yml and the A340 limitation sheet), max operating altitude 41,100 ft, landing gear VLO extension 250 kt / retraction 220 kt, VLE 250 kt / M0.55; load factors clean -1/+2.5 g, slats extended 0/+2.0 g (A340 limitation sheet); bank angle protection 67 deg in normal law (FCOM flight controls); autopilot bank limit 25 deg (managed lateral guidance)'
  vmo_kt: 330
  mmo: 0.86
  max_operating_altitude_ft: 41100
  vlo_extend_kt: 250
  vlo_retract_kt: 220
  vle_kt: 250
  mle: 0.55
  max_bank_deg: 67
  autopilot_max_bank_deg: 25
  load_factor_clean: [-1.0, 2.5]
  load_factor_flaps: [0.0, 2.0]

fuel:
  source: 'AVIADDICTS tank table (outer 3,650 L x2, inner 42,775 L x2, centre 42,420 L, trim 6,230 L, total 141,500 L; optional ACT 7,200 L not fitted); a PPRuNe A340-300 post gives a slightly smaller mod (138,639 L). Arms are estimated (tank planform centroid from the general-arrangement drawing, 29.7 deg sweep), metres aft of LEMAC, +-1.5 m; not from the weight-and-balance manual'
  density_kg_per_l: 0.785
  usable_capacity_l: 141500
  tanks:
    - {name: outer_left, capacity_l: 3650, arm_m: 9.0}
    - {name: inner_left, capacity_l: 42775, arm_m: 2.0}
    - {name: center, capacity_l: 42420, arm_m: -2.5}
    - {name: inner_right, capacity_l: 42775, arm_m: 2.0}
    - {name: outer_right, capacity_l: 3650, arm_m: 9.0}
    - {name: trim, capacity_l: 6230, arm_m: 29.0}

procedures:
  source: 'Take-off CONF 2, landing CONF FULL and the approach configurations 1-2-3-FULL (FCOM 3.03, recalled); climb 300 KCAS, descent 300 KCAS, cruise Mach 0.82 (A340-300 typical ECON cruise, capped at MMO - 0.04; recalled); VR 1.10, V2 1.18, VREF 1.23 VS1G, minimum manoeuvre 1.30 VS1G (conventions as for the 747); rotation attitude 9 deg, climb-out pitch limit 17.5 deg (tail strike 11.5 deg less 2.5 deg; FCTM, recalled)'
  takeoff_flap: '2'
  landing_flap: FULL
  approach_flaps: ['1', '2', '3', FULL]
  climb_cas_kt: 300
  cruise_mach: 0.82
  descent_cas_kt: 300
  rotation_pitch_deg: 9.0
  climb_pitch_max_deg: 17.5

handling:
  source: 'CL_alpha 6.3 /rad: the 747 CR-2144 value scaled by the ratio of DATCOM wing lift-curve slopes (A 10.06 / half-chord sweep 27 deg against A 7.91 / 35 deg: 4.56 / 4.08 per rad at M0.2). CL0 per detent estimated: clean 0.30 gives 2.5 deg cruise attitude at CL 0.58; CONF FULL 0.95 gives about 2.3 deg on a 3 deg glide at VLS+5. Pitch limits +25/-15 deg (inside normal law +30/-15, FCOM 1.27.20, recalled). Tail strike 11.5 deg (A340-300 with oleos compressed, FCTM geometry chart, recalled: verify). Wing height 4.5 m (estimated, general arrangement). Friction, braking and actuator times as for the 747'
  cl_alpha_per_rad: 6.3
  cl0_by_detent: {clean: 0.30, '1': 0.32, '1+F': 0.50, '2': 0.65, '3': 0.75, FULL: 0.95}
  tail_strike_pitch_deg: 11.5
  roll_rate_max_deg_s: 7.0
  wing_height_m: 4.5

engine_model:
  source: 'CFM56-5C4, plausible ECAM figures (recalled): ground idle N1 21 % / N2 60 %, take-off N1 about 98 %, EGT about 400 C idle / 850 C take-off at SL ISA (red line 965 C). Thrust reversers only on the inboard engines 2 and 3 (A340-200/-300). Reverse fraction and spool times as for the 747 (estimated)'
  n1_idle_pct: 21.0
  n1_takeoff_pct: 98.0
  n2_idle_pct: 60.0
  n2_takeoff_pct: 100.0
  egt_idle_c: 400.0
  egt_takeoff_c: 850.0
  egt_start_peak_c: 600.0
  oil_pressure_idle_psi: 28.0
  oil_pressure_takeoff_psi: 65.0
  reverser_fitted: [false, true, true, false]
  start_time_s: 45.0

engine_indication:
  source: 'unconfirmed: CFM56-5C limits not found; sister CFM56-5B figures (A320 training cards via reference eicas.md); take-off thrust N1 75 % is the 747 GE figure (unconfirmed); oil figures are the CF6 ones as placeholders (unconfirmed)'
  model: CFM56-5C4
  takeoff_thrust_n1_pct: 75.0
  egt_amber_inhibit_s: 300
  egt_amber_inhibit_engine_out_s: 600
  n1_pct: {red_high: 104.0, source: 'CFM56-5B, unconfirmed for -5C', unconfirmed: true}
  n2_pct: {red_high: 105.0, source: 'CFM56-5B, unconfirmed for -5C', unconfirmed: true}
  egt_c: {red_high: 950, amber_high: 915, start_red_high: 725, source: 'CFM56-5B: TOGA 950, MCT 915, start 725 C; unconfirmed for -5C', unconfirmed: true}
  oil_press_psi:
    source: 'placeholder (CF6 schedule, idle N2 60 % of the plant), unconfirmed'
    red_low: {vs: n2_pct, points: [[60, 10], [105, 35]]}
    amber_low: 15
    unconfirmed: true
  oil_temp_c: {amber_high: 160, red_high: 175, source: 'placeholder (CF6), unconfirmed', unconfirmed: true}
  oil_qty_qt: {amber_low: 4, source: 'placeholder (CF6), unconfirmed', unconfirmed: true}
  vib_units: {amber_high: 4.0, source: 'placeholder (CF6), unconfirmed', unconfirmed: true}

# The fuel system as the plant models it and the FCMCs manage it (schema and checks:
# avionics_common/fuel_layout.py build_layout). Arms here are metres aft of the datum;
# fuel.tanks above lists the same tanks (capacities equal, arms aft of LEMAC): the loader checks.
fuel_system:
  source: >-
    Tanks (aviaddicts A340 wiki, as in the type's fuel section): outer 2 x 3,650 L, inner
    2 x 42,775 L, centre 42,420 L, trim (THS) 6,230 L, total 141,500 L; density the type's
    0.785 kg/L. Geometry: MAC 7.26 m (type file); LEMAC 25.2 m aft of the datum (the nose)
    and the 63.7 m fuselage are estimated (unconfirmed: no weight-and-balance manual at
    hand). Tank arms estimated: the type file's estimated arms aft of LEMAC (+-1.5 m) moved
    to the datum. Engines are always fed from the inner tanks (two collector cells per inner
    tank, one main and one standby pump per engine); the centre tank transfers into the
    inners, the trim tank to and from them through the trim pipe, the outers by gravity
    last (reference). Pump rates estimated: feed 3.0 kg/s (CFM56-5C take-off flow about
    1.6 kg/s), centre transfer 3.0 kg/s per side, trim aft transfer 1.5 kg/s, trim forward
    transfer 3.0 kg/s (so that a full trim tank empties within the 35 min the FCMS allows
    before arrival; the reference's 75 min without the pump suggests about half that by
    gravity); outer gravity
    transfer 1.0 kg/s per side; valve travel 4 s (estimated as on the 747-400). The 747-400
    pair rule does not apply (pair loss 0). Unusable fuel and float-switch levels estimated.
  density_kg_per_l: 0.785
  usable_capacity_l: 141500
  datum: 'the nose (estimated)'
  lemac_m: 25.2
  mac_m: 7.26
  fuselage_m: [0.0, 63.7]
  pair_pressure_loss: 0.0
  tanks:
    - {name: outer_left, capacity_l: 3650, arm_m: 34.2, unusable_l: 10, densitometer: false, low_level_kg: 100}
    - {name: inner_left, capacity_l: 42775, arm_m: 27.2, unusable_l: 60, densitometer: true, low_level_kg: 1000}
    - {name: center, capacity_l: 42420, arm_m: 22.7, unusable_l: 80, densitometer: true, low_level_kg: 200}
    - {name: inner_right, capacity_l: 42775, arm_m: 27.2, unusable_l: 60, densitometer: true, low_level_kg: 1000}
    - {name: outer_right, capacity_l: 3650, arm_m: 34.2, unusable_l: 10, densitometer: false, low_level_kg: 100}
    - {name: trim, capacity_l: 6230, arm_m: 54.2, unusable_l: 20, densitometer: true, low_level_kg: 100}
  engines:
    - {name: eng_1, tank: inner_left, crossfeed: xfeed_1}
    - {name: eng_2, tank: inner_left, crossfeed: xfeed_2}
    - {name: eng_3, tank: inner_right, crossfeed: xfeed_3}
    - {name: eng_4, tank: inner_right, crossfeed: xfeed_4}
  pumps:
    - {name: eng_1_main, tank: inner_left, kind: boost, feeds: eng_1, rate_kg_s: 3.0, rank: 1}
    - {name: eng_1_stby, tank: inner_left, kind: boost, feeds: eng_1, rate_kg_s: 3.0, rank: 1}
    - {name: eng_2_main, tank: inner_left, kind: boost, feeds: eng_2, rate_kg_s: 3.0, rank: 1}
    - {name: eng_2_stby, tank: inner_left, kind: boost, feeds: eng_2, rate_kg_s: 3.0, rank: 1}
    - {name: eng_3_main, tank: inner_right, kind: boost, feeds: eng_3, rate_kg_s: 3.0, rank: 1}
    - {name: eng_3_stby, tank: inner_right, kind: boost, feeds: eng_3, rate_kg_s: 3.0, rank: 1}
    - {name: eng_4_main, tank: inner_right, kind: boost, feeds: eng_4, rate_kg_s: 3.0, rank: 1}
    - {name: eng_4_stby, tank: inner_right, kind: boost, feeds: eng_4, rate_kg_s: 3.0, rank: 1}
    - {name: ctr_l, tank: center, kind: transfer, to: [inner_left], rate_kg_s: 3.0}
    - {name: ctr_r, tank: center, kind: transfer, to: [inner_right], rate_kg_s: 3.0}
    - {name: trim_fwd, tank: trim, kind: transfer, to: [inner_left, inner_right], via: trim_isol, rate_kg_s: 3.0}
    - {name: trim_aft_ctr, tank: center, kind: transfer, to: [trim], via: trim_isol, rate_kg_s: 1.5}
    - {name: trim_aft_l, tank: inner_left, kind: transfer, to: [trim], via: trim_isol, rate_kg_s: 0.75}
    - {name: trim_aft_r, tank: inner_right, kind: transfer, to: [trim], via: trim_isol, rate_kg_s: 0.75}
  valves:
    - {name: xfeed_1, kind: crossfeed, travel_s: 4}
    - {name: xfeed_2, kind: crossfeed, travel_s: 4}
    - {name: xfeed_3, kind: crossfeed, travel_s: 4}
    - {name: xfeed_4, kind: crossfeed, travel_s: 4}
    - {name: outer_xfr_l, kind: transfer, travel_s: 4}
    - {name: outer_xfr_r, kind: transfer, travel_s: 4}
    - {name: trim_isol, kind: isolation, travel_s: 4}
  gravity:
    - {name: outer_left_to_inner, from: outer_left, to: inner_left, valve: outer_xfr_l, rate_kg_s: 1.0}
    - {name: outer_right_to_inner, from: outer_right, to: inner_right, valve: outer_xfr_r, rate_kg_s: 1.0}
  # refuel order, simplified: outers, inners, centre, trim
  loading: [[outer_left, outer_right], [inner_left, inner_right], [center], [trim]]
  sensors:
    source: >-
      The project's FQIS specification, as for the 747-400 (A330/A340 FCMS: probe heights to
      volume to mass with densitometers; accuracy not published): probe gain 0.15 %, zero
      0.01 % of capacity, noise 0.05 % of capacity per sample in a full tank (x the square root of the fill); densitometers 0.10 % bias,
      0.02 % noise, uncovered below 3 %; float switches +-15 kg, 20 kg hysteresis (1-sigma).
      The outer tanks are taken to have no densitometer (estimated).
    probe_scale_sigma: 0.0015
    probe_offset_sigma: 0.0001
    probe_noise_sigma: 0.0005
    densitometer_bias_sigma: 0.0010
    densitometer_noise_sigma: 0.0002
    densitometer_min_fraction: 0.03
    float_switch_sigma_kg: 15
    float_switch_hysteresis_kg: 20
