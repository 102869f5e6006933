# Boeing 747-400 (passenger, 875,000-lb MTOW variant) with 4 x GE CF6-80C2B1F.
# Schema: ros2_ws/aircraft/README.md. Units are in the key names; the loader converts to SI.
# Every block carries a `source:` note. "as published" = figure taken from the cited
# document (quoted from memory of the public edition where marked "recalled": verify
# against the revision in hand); "estimated" = how it was derived is stated.
schema_version: 1
type: b744
name: Boeing 747-400
manufacturer: Boeing
icao_type: B744
variant: 747-400 passenger, MTOW 875,000 lb, CF6-80C2B1F

references:
  D6-58326-1: 'Boeing, "747-400 Airplane Characteristics for Airport Planning", D6-58326-1, Rev D (Dec 2002) / May 2011 pages'
  FCOM: 'Boeing 747-400 Flight Crew Operations Manual, Limitations (L.10) and Fuel System Description (12.10); values recalled from public copies'
  ICAO-EEDB: 'ICAO Aircraft Engine Emissions Databank, CF6-80C2B1F, UID 2GE045 (as carried in OpenAP 2.6.2 data/engine/engines.csv)'
  OpenAP: 'OpenAP 2.6.2 data files (data/aircraft/b744.yml, data/dragpolar/b744.yml, data/engine/engines.csv); drag polar from Sun, Hoekstra, Ellerbroek, "Estimating aircraft drag polar using open flight surveillance data and a stochastic total energy model", Transportation Research Part C 114 (2020)'
  Svoboda: 'C. Svoboda, "Turbofan engine database as a preliminary design tool", Aircraft Design 3 (2000) 17-31 (cruise thrust/SFC columns of OpenAP engines.csv)'
  Mattingly: 'J. D. Mattingly, W. H. Heiser, D. T. Pratt, "Aircraft Engine Design", 2nd ed., AIAA 2002, eq. 2.45 (high-bypass turbofan thrust lapse)'
  Mason: 'W. H. Mason, "Configuration Aerodynamics", Virginia Tech course notes, ch. 7 (Korn equation with sweep; Lock''s fourth-power drag rise)'
  Roskam: 'J. Roskam, "Airplane Design Part I", Table 3.6 (first estimates of flap and gear drag increments and Oswald factor)'
  BADA3: 'EUROCONTROL, "User Manual for the Base of Aircraft Data (BADA) Revision 3.x", section 3.7 (max cruise thrust = 0.95 x max climb thrust, C_Tcr)'
  Thesis: 'seed thesis ch. 3, eq. 3.38/3.41 (parabolic polar), 3.43-3.49 (corrected thrust and SFC), 3.26-3.28 (weight equation)'

masses:
  source: 'D6-58326-1 sec. 2.1.1 for the 875,000-lb variant (MTOW 875,000 lb, MLW 630,000 lb, MZFW 542,500 lb); OEW is the typical spec value 394,088 lb (operator and engine dependent; same figure quoted by aircraftinvestigation.info B744 data sheet)'
  oew_kg: 178756
  mzfw_kg: 246074
  mlw_kg: 285763
  mtow_kg: 396893
  mrw_kg: 397800          # max taxi 877,000 lb, D6-58326-1 sec. 2.1.1
  zfw_cg_mac: 0.25          # typical zero-fuel CG, fraction of the MAC: estimated mid-envelope (no weight-and-balance manual at hand)

geometry:
  source: 'D6-58326-1 sec. 2.1/2.2 (wing area 5,650 ft2 with the -400 tip extension, span 211 ft 5 in); MAC 327.78 in (747 weight-and-balance reference chord, LEMAC at BS 1339.9); sweep and mean t/c from OpenAP data/aircraft/b744.yml'
  wing_area_m2: 524.9
  wing_span_m: 64.44
  mac_m: 8.326
  sweep_quarter_chord_deg: 37.5
  thickness_to_chord: 0.094

aerodynamics:
  clean:
    source: 'OpenAP data/dragpolar/b744.yml (cd0 0.021, e 0.816, i.e. k = 1/(pi AR e) = 0.049 at AR 7.91; Sun et al. 2020). Cross-check (estimated): a Breguet estimate from Boeing''s published range (7,260 nm with 416 passengers at 875,000 lb MTOW; TSFC 0.59 lb/lbf/h, 5 % contingency and alternate reserves) gives a mean cruise L/D near 16.7, about 10 % better than this polar at CL 0.51 (15.1 without wave drag); the published polar is kept, so cruise fuel burn may read high by that much'
    cd0: 0.021
    oswald_efficiency: 0.816
  compressibility:
    source: 'estimated. Korn equation with sweep (Mason ch. 7) Mdd = kappa/cos(L) - (t/c)/cos^2(L) - CL/(10 cos^3(L)) and Lock''s law dCD = 20 (M - Mcr)^4 with Mcr = Mdd - 0.108. kappa 0.89 lies between Mason''s 0.87 (conventional sections) and 0.95 (supercritical); chosen so that Mdd at CL 0.5 is 0.87, just above the normal cruise Mach 0.85 (the D6-58326-1 payload/range is given at M0.85): 12 counts of wave drag at M0.85, CL 0.51'
    korn_factor: 0.89
  landing_gear:
    source: 'OpenAP data/dragpolar/b744.yml `gears` (Mair & Birdsall eq. 6.1), inside Roskam Table 3.6 range 0.015-0.025'
    delta_cd0: 0.015
  speedbrake:
    source: 'estimated. Flight-detent speedbrake taken to add 0.020 to CD0 (about +60 to +80 % of clean drag at descent speeds) and to lower CLmax by 0.10 at full deflection; scales linearly with the handle 0..1'
    delta_cd0_full: 0.020
    delta_cl_max_full: -0.10
  takeoff_detents: ["10", "20"]
  landing_detents: ["25", "30"]
  configurations:
    # 1-g CLmax (low Mach). Landing anchor: VREF30 = 154 kt at MLW 285.8 t (Boeing flap
    # manoeuvre schedule UP = VREF30+80 kt = 234 kt at 285 t in a published 747-400 AOM
    # speed table; also "VREF 154 kt at max landing weight" quoted in the FlightGear 747-400
    # FDM notes), with VREF = 1.3 VS(FAR) = 1.23 VS1G -> CLmax 30 = 2.10 on 524.9 m2.
    # Other detents estimated; checked against the manoeuvre schedule (UP = VREF30+80,
    # 1 = +60, 5 = +40, 10 = +20, 20 = +10): every manoeuvre speed stays >= 1.23 VS1G.
    # Drag increments: Roskam Table 3.6 (take-off flaps dCD0 0.010-0.020, e - 0.05;
    # landing flaps dCD0 0.055-0.075, e - 0.10) spread over the detents with the flap angle,
    # plus about 0.004 for the leading-edge Kruegers. Flap placard speeds: FCOM L.10.
    - name: clean
      aliases: [UP, "0"]
      source: 'CLmax estimated (1-g, swept wing 37.5 deg); VMO applies (no VFE)'
      flap_deg: 0
      slat_deg: 0
      delta_cd0: 0.0
      oswald_efficiency: 0.816
      cl_max: 1.30
    - name: "1"
      source: 'FCOM L.10 placard 280 kt; inboard Kruegers, TE 1 deg; increments estimated as above'
      flap_deg: 1
      slat_deg: 0  # leading-edge Krueger flaps, no slat angle
      delta_cd0: 0.004
      oswald_efficiency: 0.81
      cl_max: 1.45
      vfe_kt: 280
    - name: "5"
      source: 'FCOM L.10 placard 260 kt; all Kruegers out; increments estimated as above'
      flap_deg: 5
      slat_deg: 0  # leading-edge Krueger flaps, no slat angle
      delta_cd0: 0.008
      oswald_efficiency: 0.80
      cl_max: 1.62
      vfe_kt: 260
    - name: "10"
      source: 'FCOM L.10 placard 240 kt; take-off flap; increments estimated (Roskam take-off range)'
      flap_deg: 10
      slat_deg: 0  # leading-edge Krueger flaps, no slat angle
      delta_cd0: 0.014
      oswald_efficiency: 0.78
      cl_max: 1.75
      vfe_kt: 240
    - name: "20"
      source: 'FCOM L.10 placard 230 kt; take-off flap; increments estimated'
      flap_deg: 20
      slat_deg: 0  # leading-edge Krueger flaps, no slat angle
      delta_cd0: 0.024
      oswald_efficiency: 0.76
      cl_max: 1.86
      vfe_kt: 230
    - name: "25"
      source: 'FCOM L.10 placard 205 kt; landing flap; CLmax from VREF25 = VREF30 + 7 kt (recalled FCOM PI table spacing); increments estimated'
      flap_deg: 25
      slat_deg: 0  # leading-edge Krueger flaps, no slat angle
      delta_cd0: 0.048
      oswald_efficiency: 0.73
      cl_max: 1.92
      vfe_kt: 205
    - name: "30"
      source: 'FCOM L.10 placard 180 kt; landing flap; CLmax from VREF30 (see above); dCD0 mid of Roskam landing range'
      flap_deg: 30
      slat_deg: 0  # leading-edge Krueger flaps, no slat angle
      delta_cd0: 0.065
      oswald_efficiency: 0.72
      cl_max: 2.10
      vfe_kt: 180

engines:
  source: 'ICAO-EEDB UID 2GE045 (rated thrust 254.26 kN, bypass ratio 5.1); CF6-80C2B1F chosen over the PW4056 because OpenAP carries cruise thrust/SFC for it (Svoboda) and uses it as the B744 default'
  model: CF6-80C2B1F
  count: 4
  bypass_ratio: 5.1
  rated_thrust_n: 254260
  thrust_lapse:
    # T/delta_t = F_rated * factor * (1 - mach_lapse*sqrt(M)) * theta_t_isa^-c * hot-day term
    # (thesis eq. 3.43-3.46 corrected thrust; Mattingly eq. 2.45 lapse and hot-day term);
    # c is solved at load time from the max-cruise reference point.
    source: 'mach_lapse 0.49 and hot_day_lapse 3.0 from Mattingly eq. 2.45 (high-bypass turbofan); the max-cruise reference (57,026 N at M0.80, 35,000 ft, ISA) from Svoboda via OpenAP engines.csv'
    mach_lapse: 0.49
    hot_day_lapse: 3.0
    max_cruise_reference:
      mach: 0.80
      pressure_altitude_ft: 35000
      thrust_n: 57026
  ratings:
    takeoff:
      source: 'rated thrust by definition (factor 1); flat rated to ISA+15 (30 C at sea level), typical for the CF6-80C2 family (recalled from GE data; verify against TCDS E13NE)'
      thrust_factor: 1.0
      flat_rated_isa_deviation_k: 15
    max_continuous:
      source: 'estimated, 0.95 of take-off corrected thrust (thesis eq. 3.47 gives P = 0.98 N/Nmax for maximum continuous)'
      thrust_factor: 0.95
      flat_rated_isa_deviation_k: 10
    max_climb:
      source: 'estimated, 0.92 of take-off corrected thrust (max climb N1 typically 2-3 % below take-off N1), flat rated to ISA+10'
      thrust_factor: 0.92
      flat_rated_isa_deviation_k: 10
    max_cruise:
      source: '0.95 x max climb (BADA3 C_Tcr = 0.95) = 0.874'
      thrust_factor: 0.874
      flat_rated_isa_deviation_k: 10
  idle:
    source: 'ICAO LTO idle mode is 7 % of rated thrust at sea-level static (ICAO Annex 16 Vol. II); Mach lapse 0.6 estimated so that flight idle at M0.85/FL350 (about 3.3 kN) is close to OpenAP''s descent idle (7 % of available take-off thrust, 3.2 kN)'
    thrust_fraction: 0.07
    mach_lapse: 0.6
  fuel_flow:
    # Corrected fuel flow Wf/(delta_t sqrt(theta_t)) = f0 + f1 (1 + kM M) T/delta_t + f2 (T/delta_t)^2:
    # f0, f1, f2 fitted at load time to the ICAO LTO points, kM to the cruise reference.
    source: 'ICAO-EEDB UID 2GE045 fuel flows at 7/30/85/100 % rated thrust (sea-level static); cruise TSFC 16.0 g/(kN s) (0.565 lb/lbf/h) at M0.80, 35,000 ft, 57,026 N from Svoboda via OpenAP engines.csv. fuel_flow_factor 1.04 (estimated) scales the fitted model from a new, bare test-bed engine to an installed in-service one: customer bleed and power offtake (about 2 %) plus in-service deterioration (about 2 %), the size of a typical FMS performance factor'
    icao_thrust_fraction: [0.07, 0.30, 0.85, 1.00]
    icao_fuel_flow_kg_s: [0.199, 0.650, 1.983, 2.422]
    cruise_reference:
      mach: 0.80
      pressure_altitude_ft: 35000
      thrust_n: 57026
      tsfc_g_per_kn_s: 16.0
    fuel_flow_factor: 1.04

limits:
  source: 'FCOM L.10 (VMO 365 KIAS / MMO 0.92, also OpenAP b744.yml; gear VLO 270 kt / M0.82, VLE 320 kt / M0.82), max certified operating altitude 45,100 ft (Boeing 747-400 specification); load factors FAR 25.337/25.345; max bank = level-turn bank at +2.5 g (acos(1/2.5), derived, no AFM bank limit); autopilot bank limit 25 deg (AFDS bank-limit selector maximum)'
  vmo_kt: 365
  mmo: 0.92
  max_operating_altitude_ft: 45100
  vlo_extend_kt: 270
  vlo_retract_kt: 270
  vle_kt: 320
  mle: 0.82
  max_bank_deg: 66
  autopilot_max_bank_deg: 25
  load_factor_clean: [-1.0, 2.5]
  load_factor_flaps: [0.0, 2.0]

fuel:
  source: 'total usable 57,285 US gal = 216,840 L (D6-58326-1 sec. 2.1.1). Per tank: the ATA 28-00 capacity table (GE aircraft) as in fuel_system below (main 1/4 4,372 US gal, main 2/3 12,545, reserve 2/3 1,322, centre 17,162, stabiliser 3,300), 0.6 % below the published total. Arms are estimated (tank planform centroid from the general-arrangement drawing, quarter-chord sweep 37.5 deg), metres aft of LEMAC, +-1.5 m; not from the weight-and-balance manual'
  density_kg_per_l: 0.785
  usable_capacity_l: 216840
  tanks:
    - {name: main_1, capacity_l: 16549.8, arm_m: 8.0}
    - {name: reserve_2, capacity_l: 5004.3, arm_m: 12.0}
    - {name: main_2, capacity_l: 47488.0, arm_m: 1.5}
    - {name: center, capacity_l: 64965.2, arm_m: -2.5}
    - {name: main_3, capacity_l: 47488.0, arm_m: 1.5}
    - {name: reserve_3, capacity_l: 5004.3, arm_m: 12.0}
    - {name: main_4, capacity_l: 16549.8, arm_m: 8.0}
    - {name: stabilizer, capacity_l: 12491.9, arm_m: 28.5}

procedures:
  source: 'Flap settings and speed schedule of the scripted profile and the FMC rule speeds: take-off flaps 20, landing flaps 30 and the approach flap sequence (FCOM Normal Procedures, recalled); climb 320 KCAS / M0.84 and descent 300 KCAS (747-400 FMC default ECON-like schedule, recalled); cruise Mach 0.84 (long-range cruise region of the 747-400, capped at MMO - 0.04); VR 1.10, V2 1.18 (FAR 25.107 asks >= 1.13 VS1G), VREF 1.23 VS1G (FAR 25.125), minimum manoeuvre 1.30 VS1G (estimated conventions); rotation attitude 8.5 deg and climb-out pitch limit 17.5 deg (tail strike 11 deg less 2.5 deg; FCTM take-off, recalled)'
  takeoff_flap: '20'
  landing_flap: '30'
  approach_flaps: ['1', '5', '10', '20', '25', '30']
  climb_cas_kt: 320
  cruise_mach: 0.84
  descent_cas_kt: 300
  rotation_pitch_deg: 8.5
  climb_pitch_max_deg: 17.5
  vr_factor: 1.10
  v2_factor: 1.18
  vref_factor: 1.23
  min_manoeuvre_factor: 1.30

handling:
  source: 'CL_alpha 5.7 /rad: NASA CR-2144 (Heffley & Jewell, "Aircraft Handling Qualities Data", 1972), B-747 low-speed cases (5.5 at M0.9). CL0 per detent estimated: clean 0.25 gives the usual 2.5 deg cruise attitude at CL 0.5; flaps 30 0.85 gives about 1.5 deg body attitude on a 3 deg glide at VREF30+5; flaps 20 0.62 gives lift-off near 7-8 deg. Tail strike 11.0 deg (11-12 deg for the 747-400 on the ground; D6-58326-1 ground clearance figures, recalled). Rolling friction 0.015 (Torenbeek, "Synthesis of Subsonic Airplane Design", 0.015-0.02 on hard runways); braking 0.35 (dry runway with anti-skid, 0.3-0.4). Wing (mean chord) height 5.5 m for ground effect, estimated from the general-arrangement drawing (D6-58326-1 sec. 2). Attitude response, actuator times (5 s per flap detent, 10 s gear) estimated'
  cl_alpha_per_rad: 5.7
  cl0_by_detent: {clean: 0.25, '1': 0.30, '5': 0.40, '10': 0.50, '20': 0.62, '25': 0.75, '30': 0.85}
  tail_strike_pitch_deg: 11.0
  roll_rate_max_deg_s: 6.0
  wing_height_m: 5.5

engine_model:
  source: 'CF6-80C2B1F, plausible EICAS figures (recalled; not from the type certificate): ground idle N1 22 % / N2 63 %, take-off N1 about 105 %, EGT about 420 C idle / 880 C take-off at SL ISA (red line 960 C). Reversers on all four engines; net reverse thrust 30 % of the forward thrust at the same spool speed (estimated; fan reversers of high-bypass engines deliver roughly 25-35 %). Spool time constants: idle to 90 % in 6-8 s'
  n1_idle_pct: 22.0
  n1_takeoff_pct: 105.0
  n2_idle_pct: 63.0
  n2_takeoff_pct: 104.0
  egt_idle_c: 420.0
  egt_takeoff_c: 880.0
  egt_start_peak_c: 620.0
  oil_pressure_idle_psi: 30.0
  oil_pressure_takeoff_psi: 75.0
  reverser_fitted: [true, true, true, true]
  start_time_s: 50.0

engine_indication:
  source: 'CF6-80C2B1F AMM 77-00 p.395 via reference eicas.md (limits); take-off thrust range N1 > 75.0 % for GE engines, FCOM 15.20.11 / AMM 27-90 via reference; EGT amber inhibit 5 min after TO/GA, 10 min engine out (reference)'
  model: CF6-80C2B1F
  takeoff_thrust_n1_pct: 75.0
  egt_amber_inhibit_s: 300
  egt_amber_inhibit_engine_out_s: 600
  n1_pct: {red_high: 117.5, source: 'AMM 77-00 p.395'}
  n2_pct: {red_high: 112.5, source: 'AMM 77-00 p.395 (113.5 % transient not modelled)'}
  egt_c: {red_high: 960, amber_high: 925, start_red_high: 750, source: 'AMM 77-00 p.395: take-off 960, max continuous 925, start 750 C'}
  oil_press_psi:
    source: 'AMM 77-00 p.395: red 10 psid at idle to 35 psid at 112 % N2, amber 15-34 psid. Unconfirmed: idle N2 taken as 63 % (the plant ground idle), amber read as a line at 15 psid'
    red_low: {vs: n2_pct, points: [[63, 10], [112, 35]]}
    amber_low: 15
    unconfirmed: true
  oil_temp_c: {amber_high: 160, red_high: 175, source: 'AMM 77-00 p.395'}
  oil_qty_qt: {amber_low: 4, source: 'AMM 77-00 p.395: low 4 US qt (6 qt differential not modelled)'}
  vib_units: {amber_high: 4.0, source: 'AMM 77-00 p.395: 0-5 units, high 4.0'}

# The fuel system as the plant models it and the FCMCs manage it (schema and checks:
# avionics_common/fuel_layout.py build_layout). Arms here are metres aft of the datum;
# fuel.tanks above lists the same tanks (capacities equal, arms aft of LEMAC): the loader checks.
fuel_system:
  source: >-
    Tank capacities: ATA 28-00 p.335 capacity table, GE aircraft, in US gal (main 1/4 4,372;
    main 2/3 12,545; reserve 2/3 1,322; centre 17,162; stabiliser 3,300) converted at
    3.785 L/gal; they add up to 215,541 L, 0.6 % below the type's published 216,840 L
    (D6-58326-1). Density: the type's fuel.density_kg_per_l (0.785; the FCOM tables use
    0.8029). Datum body station 0; LEMAC BS 1339.9 in, MAC 327.78 in (747 weight-and-balance
    reference chord, as in the type's geometry note); nose BS 90, overall length 70.66 m.
    Tank arms estimated: the type file's estimated arms aft of LEMAC (tank planform
    centroids, +-1.5 m) moved to the datum; not from the weight-and-balance manual.
    Unusable fuel estimated (no source at hand), small, below every pick-up.
    Pumps: 2 boost per main (one feeds one engine at take-off), 2 override/jettison in mains
    2/3 and 2 in the centre tank (one feeds two engines), pressure order CWT pair > O/J 2/3 >
    boost, a single CWT pump overrides neither O/J 2/3 nor an outboard main's pair (FCOM
    p.1454): ranks 3/2/1 with a pair loss of 2.5 rank. Pump rates estimated from those
    statements (CF6-80C2 take-off flow about 3 kg/s per engine): boost 3.5 kg/s, O/J
    7 kg/s. O/J 2/3 standpipe about 3,200 kg, CWT O/J pumps draw to about 1,185 kg (FCOM
    p.1454, ATA p.335/443). CWT jet-pump scavenge about 1,200 lb/h in total, two jet pumps
    into each of mains 2/3 (ATA p.512): 0.0756 kg/s per side. HST pumps: one can move all
    HST fuel (FCOM p.1455); rate estimated 2.5 kg/s each. Valves: crossfeed and spar valves
    travel 3-5 s (ATA p.464): 4 s for all valves (estimated for the others). Reserve
    transfer by gravity through four valves 2A/2B/3A/3B (ATA p.498-500), rate estimated
    1.5 kg/s per valve; main 1/4 transfer valves (jettison) gravity to about 3,200 kg left
    in mains 1/4 (FCOM p.1464), rate estimated 2 kg/s. Jettison: CWT, main 2, main 3 and HST
    jettison valves to the jettison manifold (ATA p.519, 524), two nozzle valves; the
    jettison flow rate is not published (reference: unconfirmed): 20 kg/s per nozzle
    estimated, 2,400 kg/min in all.
  density_kg_per_l: 0.785
  usable_capacity_l: 216840
  datum: 'body station 0 (90 in ahead of the nose)'
  lemac_m: 34.0335
  mac_m: 8.326
  fuselage_m: [2.286, 72.946]
  pair_pressure_loss: 2.5
  tanks:
    - {name: main_1, capacity_l: 16549.8, arm_m: 42.03, unusable_l: 40, densitometer: true, low_level_kg: 700}
    - {name: reserve_2, capacity_l: 5004.3, arm_m: 46.03, unusable_l: 15, densitometer: false, low_level_kg: 150}
    - {name: main_2, capacity_l: 47488.0, arm_m: 35.53, unusable_l: 80, densitometer: true, low_level_kg: 700}
    - {name: center, capacity_l: 64965.2, arm_m: 31.53, unusable_l: 150, densitometer: true, low_level_kg: 1000}
    - {name: main_3, capacity_l: 47488.0, arm_m: 35.53, unusable_l: 80, densitometer: true, low_level_kg: 700}
    - {name: reserve_3, capacity_l: 5004.3, arm_m: 46.03, unusable_l: 15, densitometer: false, low_level_kg: 150}
    - {name: main_4, capacity_l: 16549.8, arm_m: 42.03, unusable_l: 40, densitometer: true, low_level_kg: 700}
    - {name: stabilizer, capacity_l: 12491.9, arm_m: 62.53, unusable_l: 50, densitometer: true, low_level_kg: 300}
  engines:
    - {name: eng_1, tank: main_1, crossfeed: xfeed_1}
    - {name: eng_2, tank: main_2, crossfeed: xfeed_2}
    - {name: eng_3, tank: main_3, crossfeed: xfeed_3}
    - {name: eng_4, tank: main_4, crossfeed: xfeed_4}
  pumps:
    - {name: main_1_fwd, tank: main_1, kind: boost, feeds: eng_1, rate_kg_s: 3.5, rank: 1}
    - {name: main_1_aft, tank: main_1, kind: boost, feeds: eng_1, rate_kg_s: 3.5, rank: 1}
    - {name: main_2_fwd, tank: main_2, kind: boost, feeds: eng_2, rate_kg_s: 3.5, rank: 1}
    - {name: main_2_aft, tank: main_2, kind: boost, feeds: eng_2, rate_kg_s: 3.5, rank: 1}
    - {name: main_3_fwd, tank: main_3, kind: boost, feeds: eng_3, rate_kg_s: 3.5, rank: 1}
    - {name: main_3_aft, tank: main_3, kind: boost, feeds: eng_3, rate_kg_s: 3.5, rank: 1}
    - {name: main_4_fwd, tank: main_4, kind: boost, feeds: eng_4, rate_kg_s: 3.5, rank: 1}
    - {name: main_4_aft, tank: main_4, kind: boost, feeds: eng_4, rate_kg_s: 3.5, rank: 1}
    - {name: ovrd_2_fwd, tank: main_2, kind: override, feeds: manifold, rate_kg_s: 7.0, rank: 2, pickup_kg: 3200, jettison_valve: jett_main_2}
    - {name: ovrd_2_aft, tank: main_2, kind: override, feeds: manifold, rate_kg_s: 7.0, rank: 2, pickup_kg: 3200, jettison_valve: jett_main_2}
    - {name: ovrd_3_fwd, tank: main_3, kind: override, feeds: manifold, rate_kg_s: 7.0, rank: 2, pickup_kg: 3200, jettison_valve: jett_main_3}
    - {name: ovrd_3_aft, tank: main_3, kind: override, feeds: manifold, rate_kg_s: 7.0, rank: 2, pickup_kg: 3200, jettison_valve: jett_main_3}
    - {name: ctr_l, tank: center, kind: override, feeds: manifold, rate_kg_s: 7.0, rank: 3, pickup_kg: 1185, jettison_valve: jett_ctr}
    - {name: ctr_r, tank: center, kind: override, feeds: manifold, rate_kg_s: 7.0, rank: 3, pickup_kg: 1185, jettison_valve: jett_ctr}
    - {name: stab_l, tank: stabilizer, kind: transfer, to: [center], via: stab_xfr, rate_kg_s: 2.5, jettison_valve: jett_stab}
    - {name: stab_r, tank: stabilizer, kind: transfer, to: [center], via: stab_xfr, rate_kg_s: 2.5, jettison_valve: jett_stab}
    - {name: scav_2, tank: center, kind: scavenge, to: [main_2], rate_kg_s: 0.0756}
    - {name: scav_3, tank: center, kind: scavenge, to: [main_3], rate_kg_s: 0.0756}
  valves:
    - {name: xfeed_1, kind: crossfeed, travel_s: 4}
    - {name: xfeed_2, kind: crossfeed, travel_s: 4}
    - {name: xfeed_3, kind: crossfeed, travel_s: 4}
    - {name: xfeed_4, kind: crossfeed, travel_s: 4}
    - {name: res_2a, kind: transfer, travel_s: 4}
    - {name: res_2b, kind: transfer, travel_s: 4}
    - {name: res_3a, kind: transfer, travel_s: 4}
    - {name: res_3b, kind: transfer, travel_s: 4}
    - {name: main_xfr_1, kind: transfer, travel_s: 4}
    - {name: main_xfr_4, kind: transfer, travel_s: 4}
    - {name: stab_xfr, kind: isolation, travel_s: 4}
    - {name: jett_ctr, kind: jettison, travel_s: 4}
    - {name: jett_main_2, kind: jettison, travel_s: 4}
    - {name: jett_main_3, kind: jettison, travel_s: 4}
    - {name: jett_stab, kind: jettison, travel_s: 4}
    - {name: nozzle_l, kind: nozzle, travel_s: 4, rate_kg_s: 20}
    - {name: nozzle_r, kind: nozzle, travel_s: 4, rate_kg_s: 20}
  gravity:
    - {name: res_2a, from: reserve_2, to: main_2, valve: res_2a, rate_kg_s: 1.5}
    - {name: res_2b, from: reserve_2, to: main_2, valve: res_2b, rate_kg_s: 1.5}
    - {name: res_3a, from: reserve_3, to: main_3, valve: res_3a, rate_kg_s: 1.5}
    - {name: res_3b, from: reserve_3, to: main_3, valve: res_3b, rate_kg_s: 1.5}
    - {name: main_1_to_2, from: main_1, to: main_2, valve: main_xfr_1, rate_kg_s: 2.0, stop_kg: 3200}
    - {name: main_4_to_3, from: main_4, to: main_3, valve: main_xfr_4, rate_kg_s: 2.0, stop_kg: 3200}
  # refuel order, simplified: the four mains in proportion to capacity, then the reserves,
  # the centre tank only with the wings full (airline loading note: CWT fuel only when all
  # main and reserve tanks are full), the stabiliser last
  loading: [[main_1, main_2, main_3, main_4], [reserve_2, reserve_3], [center], [stabilizer]]
  sensors:
    source: >-
      The project's FQIS specification (no 747-400 figure found; an AMM quote of +-0.6 % empty
      to +-3 % full is unconfirmed): probe gain 0.15 %, zero 0.01 % of capacity, slosh noise
      0.05 % of capacity per 200 ms sample in a full tank (x the square root of the fill); densitometers 0.10 % bias, 0.02 % noise, uncovered
      below 3 % fill; float switches +-15 kg, 20 kg hysteresis. 1-sigma, biases drawn once per
      flight. Reserve tanks have no densitometer (ATA p.388).
    probe_scale_sigma: 0.0015
    probe_offset_sigma: 0.0001
    probe_noise_sigma: 0.0005
    densitometer_bias_sigma: 0.0010
    densitometer_noise_sigma: 0.0002
    densitometer_min_fraction: 0.03
    float_switch_sigma_kg: 15
    float_switch_hysteresis_kg: 20
