# The alert table of the EICAS (Boeing 747-400 crew alerting; the A340's ECAM differs
# where noted). Loaded and checked by src/eicas_node/eicas_node/alert_table.py; the
# signals the conditions use are listed in src/eicas_node/eicas_node/signals.py.
#
# Sources: Boeing 747-400 FCOM
# D6-30151-400 ch. 15 (levels, ordering, inhibits), AMM/training ATA 31 (aurals),
# AMM 27-90 (take-off configuration), CF6-80C2 AMM 77-00 (engine limits), FlyByWire's
# FWC structure. A message text or threshold the reference does not give is marked
# "project" (chosen here) or "unconfirmed" (a lead, not a fact) in its note.
#
# message keys
#   number      its number on the bus (page words, status entries): stable, 1..511;
#               a 'per:' entry takes number, number+1, ... for its items
#   id          unique name (default: the text in capitals with _ for other characters)
#   text        as the crew reads it; a leading '>' means "no QRH action"
#   level       WARNING, CAUTION, ADVISORY, MEMO or STATUS
#   condition   when the message is true (expression language: eicas_node/expr.py)
#   clear       optional: the message then clears only when this is true (hysteresis)
#               or when its condition's data go invalid; without it, a non-latching
#               message clears at the first step its condition is not true
#   delay_s     confirmation delay: the condition must hold this long
#   latching    stays after its condition clears, until RCL (crew alerts) or the
#               maintenance reset (STATUS)
#   inhibits    the inhibit windows it obeys (default: its level's)
#   suppresses  message ids this one hides while it is shown (message-on-message)
#   aural       bell, siren, wailer, owl, chime or none (default: its level's)
#   reset_silences  the master light's reset silences its aural (default: the aural's)
#   master      lights the master WARNING / CAUTION light (default: its level's)
#   listed      shown in the message list (no: lights the master light only)
#   ata         ATA chapter; unit: the LRU (wiring name) of a STATUS entry
#   per         expand over a set below; {placeholders} in text, id, condition, ...

version: 1

display:
  source: 'FCOM 15.10 via reference: 11 lines a page; RECALL while pressed + 1 s'
  lines_per_page: 11
  recall_s: 1.0

aurals:
  # ATA 31-51 p.159-160 via reference: priority wailer > siren > bell > owl > chime, the
  # lower waits. Master reset silences the bell, not the take-off CONFIG siren.
  wailer: {code: 5, priority: 5, mode: continuous, min_s: 1.0, reset_silences: no}     # AP DISC, >= 1 s
  siren:  {code: 4, priority: 4, mode: continuous, reset_silences: no}
  bell:   {code: 3, priority: 3, mode: continuous, reset_silences: yes}
  owl:    {code: 2, priority: 2, mode: once, duration_s: 0.64}                         # 4 x 160 ms sweeps
  chime:  {code: 1, priority: 1, mode: once, duration_s: 0.5}                          # length unconfirmed

levels:
  # FCOM 15.10/15.20 via reference
  WARNING:  {code: 1, master: yes, aural: bell, inhibits: [power_up, takeoff_warning]}
  CAUTION:  {code: 2, master: yes, aural: owl,
             inhibits: [power_up, before_start, engine_start, takeoff_caution, landing_caution]}
  ADVISORY: {code: 3, master: no, aural: none, inhibits: [power_up, engine_start]}
  MEMO:     {code: 4, master: no, aural: none, inhibits: [power_up]}
  STATUS:   {code: 5, master: no, aural: none, latching: yes,
             inhibits: [power_up, status_cue_takeoff, status_cue_landing]}

sets:
  engine: [{n: 1}, {n: 2}, {n: 3}, {n: 4}]
  irs: [{u: l, U: L}, {u: c, U: C}, {u: r, U: R}]
  adc: [{n: 1, S: CAPT}, {n: 2, S: F/O}, {n: 3, S: AUX}]
  fcc: [{u: l, U: L}, {u: c, U: C}, {u: r, U: R}]
  fmc: [{u: l, U: L, SIDE: LEFT}, {u: r, U: R, SIDE: RIGHT}]
  fcmc: [{n: 1}, {n: 2}]
  xpdr: [{u: l, U: L, unit: xpdr_1}, {u: r, U: R, unit: xpdr_2}]

phases:
  source: 'AMM via reference: pitch > 5 deg stands for V1/rotation when CAS is invalid; project: rotation = pitch above 5 deg on the ground'
  rotation: on_ground and pitch_deg > 5

inhibits:
  # An alert raised while a window it obeys is open is held for the window's effects
  # (display: not listed; master: no master light; aural: no sound; status_cue: no cue)
  # and gets them when the window closes, if it is still active (FCOM via reference:
  # "alerts raised in an inhibit sound at its end").
  power_up:
    description: the first 5 s after power-up, while the sources' first words arrive
    source: 'project, after the FlyByWire FWC 5 s start-up inhibit'
    while: eicas_time_s < 5
    effects: [display, master, aural, status_cue]
  before_start:
    description: on the ground with every fuel control at CUTOFF, no master CAUTION or beeper (message shown)
    source: FCOM p.1586-1602 via reference
    while: on_ground and eng_run_count == 0
    effects: [master, aural]
  engine_start:
    description: from an engine start until idle, abort or 5 min, new cautions and advisories suppressed
    source: FCOM via reference
    open: eng_starting_any
    close: not eng_starting_any or window_open_s > 300
    effects: [display, master, aural]
  takeoff_caution:
    description: master CAUTION and beeper from 80 kt at take-off thrust until 400 ft RA or 20 s after rotation; after a rejected take-off until below 75 kt
    source: FCOM via reference (109 PW passenger; the 405 freighter has 800 ft / 30 s)
    open: >-
      on_ground and cas_kt >= 80 and ((eng2_n1_pct > takeoff_thrust_n1_pct and not eng2_reverser_deployed)
      or (eng3_n1_pct > takeoff_thrust_n1_pct and not eng3_reverser_deployed))
    close: radio_height_ft > 400 or time_since_rotation_s > 20 or (on_ground and cas_kt < 75)
    effects: [master, aural]
  takeoff_warning:
    description: fire bell and master WARNING for new warnings (not CONFIG GEAR) from V1 until 400 ft RA or 25 s after V1
    source: 'FCOM via reference; AMM: V1 from CAS, or pitch > 5 deg if V1/CAS invalid (v1_passed)'
    open: >-
      on_ground and v1_passed and ((eng2_n1_pct > takeoff_thrust_n1_pct and not eng2_reverser_deployed)
      or (eng3_n1_pct > takeoff_thrust_n1_pct and not eng3_reverser_deployed))
    close: radio_height_ft > 400 or window_open_s > 25 or (on_ground and cas_kt < 75)
    effects: [master, aural]
  config_gear:
    description: CONFIG GEAR inhibited from lift-off until 800 ft RA or 140 s
    source: FCOM via reference
    open: not on_ground
    close: radio_height_ft > 800 or window_open_s > 140
    effects: [display, master, aural]
  ground_eng_fail:
    description: ENG FAIL inhibited on the ground
    source: FCOM via reference
    while: on_ground
    effects: [display, master, aural]
  landing_caution:
    description: master CAUTION and beeper (all cautions but AUTOPILOT, AUTOTHROT DISC, NO AUTOLAND) from 200 ft RA with LAND 2/3 until 75 kt, 40 s after touchdown, or a go-around above 800 ft RA
    source: FCOM via reference
    open: not on_ground and radio_height_ft < 200 and autoland_status >= 2
    close: (on_ground and cas_kt < 75) or time_since_touchdown_s > 40 or radio_height_ft > 800
    effects: [master, aural]
  status_cue_takeoff:
    description: STATUS cue from engine start to 30 min after lift-off
    source: FCOM via reference
    open: eng_starting_any
    close: time_since_lift_off_s > 1800 or (on_ground and eng_run_count == 0)
    effects: [status_cue]
  status_cue_landing:
    description: STATUS cue from 800 ft RA to 75 kt
    source: FCOM via reference
    open: not on_ground and radio_height_ft < 800
    close: (on_ground and cas_kt < 75) or radio_height_ft > 800 or time_since_touchdown_s > 60
    effects: [status_cue]

messages:
  # ------------------------------------------------------------------ warnings
  - {number: 1, per: engine, text: 'FIRE ENG {n}', level: WARNING, aural: bell, ata: 26,
     condition: 'eng{n}_fire', delay_s: 0, latching: no}
  - {number: 10, text: '>AUTOPILOT DISC', level: WARNING, aural: wailer, ata: 22,
     condition: ap_disconnect_warning, delay_s: 0, latching: no,
     note: 'the FCC holds its disconnect warning bit; wailer on PW aircraft (siren on the GE freighter)'}
  - number: 11
    text: '>CONFIG FLAPS'
    level: WARNING
    aural: siren
    ata: 27
    condition: >-
      on_ground and eng_run_count >= 3
      and ((eng2_n1_pct > takeoff_thrust_n1_pct and not eng2_reverser_deployed)
           or (eng3_n1_pct > takeoff_thrust_n1_pct and not eng3_reverser_deployed))
      and not flaps_takeoff and not v1_passed
    clear: >-
      flaps_takeoff or ((eng2_n1_pct <= takeoff_thrust_n1_pct or eng2_reverser_deployed)
                        and (eng3_n1_pct <= takeoff_thrust_n1_pct or eng3_reverser_deployed))
    delay_s: 0
    latching: no
    note: 'FCOM 15.20.11 / AMM 27-90: armed until V1; clears when corrected or thrust leaves the take-off range (AMM 10 s later: not modelled); reverse thrust on the landing roll is not take-off thrust (project: the reverser flag)'
  - number: 12
    id: CONFIG_GEAR_FLAPS
    text: '>CONFIG GEAR'
    level: WARNING
    aural: siren
    reset_silences: no
    ata: 32
    condition: not on_ground and not gear_down_locked and flaps_landing
    delay_s: 0
    latching: no
    inhibits: [power_up, config_gear]
    suppresses: [CONFIG_GEAR_LEVER]
    note: 'landing flaps with the gear not down: not resettable (GEAR OVRD only)'
  - number: 13
    id: CONFIG_GEAR_LEVER
    text: '>CONFIG GEAR'
    level: WARNING
    aural: siren
    reset_silences: yes
    ata: 32
    condition: >-
      not on_ground and not gear_down_locked and radio_height_ft < 800
      and min(eng1_lever_pct, eng2_lever_pct, eng3_lever_pct, eng4_lever_pct) < 1
    delay_s: 0
    latching: no
    inhibits: [power_up, config_gear]
    note: 'a thrust lever closed below 800 ft RA with the gear not down; master reset silences it. Lever closed = within 1 % of idle (project)'
  - {number: 14, text: '>OVERSPEED', level: WARNING, aural: siren, reset_silences: no, ata: 34,
     condition: cas_kt > vmo_kt, delay_s: 0, latching: no, note: 'vmo_kt is the ADC 207 word: VMO or MMO as a CAS, whichever is lower'}
  - {number: 15, text: PULL UP, level: WARNING, aural: none, listed: no, ata: 34, condition: gpws_pull_up, inhibits: [power_up],
     delay_s: 0, latching: no, note: 'on the PFD; EICAS lights master WARNING only (the voice is the GPWS own)'}
  - {number: 16, text: WINDSHEAR, level: WARNING, aural: none, listed: no, ata: 34, condition: gpws_windshear, inhibits: [power_up],
     delay_s: 0, latching: no, note: 'on the PFD; master WARNING only'}

  # ------------------------------------------------------------------ engines
  - {number: 20, per: engine, text: 'ENG {n} FAIL', level: CAUTION, ata: 72, delay_s: 0.5, latching: no,
     condition: 'eng{n}_flameout or (not eng{n}_fuel_cutoff and not eng{n}_starting and eng{n}_n2_pct < 50)',
     inhibits: [power_up, before_start, engine_start, takeoff_caution, landing_caution, ground_eng_fail],
     suppresses: ['ENG_{n}_OIL_PRESS'],
     note: 'flameout, or N2 below 50 % with the fuel control at RUN (sub-idle threshold and delay: project)'}
  - {number: 24, per: engine, text: '>ENG {n} SHUTDOWN', level: CAUTION, master: no, aural: none, ata: 76,
     condition: 'not on_ground and eng{n}_fuel_cutoff', delay_s: 0.5, latching: no,
     suppresses: ['ENG_{n}_FAIL'], note: 'caution without master light or beeper (FCOM via reference); airborne only (project)'}
  - {number: 28, per: engine, text: 'ENG {n} OIL PRESS', level: ADVISORY, ata: 79, delay_s: 2, latching: no,
     condition: 'eng{n}_oil_press_colour == 2', note: 'oil pressure at the red line; delay project'}
  - {number: 32, per: engine, text: 'ENG {n} OIL TEMP', level: ADVISORY, ata: 79, delay_s: 2, latching: no,
     condition: 'eng{n}_oil_temp_colour >= 1', note: 'oil temperature in the amber band or above; delay project'}
  - {number: 36, per: engine, text: 'ENG {n} EGT', level: CAUTION, ata: 77, delay_s: 0, latching: no,
     condition: 'eng{n}_egt_colour == 2', note: 'EGT over its red line (text and level: project)'}
  - {number: 40, per: engine, text: 'ENG {n} REVERSER', level: CAUTION, ata: 78, delay_s: 0.5, latching: no,
     condition: 'eng{n}_reverser_deployed and not on_ground', note: 'reverser unlocked in flight (level and delay: project)'}
  - {number: 44, per: engine, text: '>ENG {n} EEC MODE', level: ADVISORY, ata: 73, delay_s: 2, latching: no,
     condition: 'eng{n}_eec_fault', note: 'EEC fault or its bus lost'}
  - {number: 140, per: engine, text: 'ENG {n} OIL QTY', level: ADVISORY, ata: 79, delay_s: 5, latching: no,
     condition: 'eng{n}_oil_qty_colour >= 1',
     note: 'oil quantity at or below the low level (4 qt) while the engine runs; the 747-400 shows it in magenta without a message: text, level and delay project'}
  - {number: 144, per: engine, text: '>ENG {n} N1 IND', level: ADVISORY, ata: 77, delay_s: 2, latching: no,
     condition: 'eng{n}_n1_fail', note: 'the EEC sends N1 with failure warning (its N1 sensor): the indication blanks; text project'}

  # ------------------------------------------------------------------ autoflight
  - {number: 50, text: '>AUTOTHROT DISC', level: CAUTION, ata: 22, delay_s: 0, latching: no,
     condition: autothrottle_disconnected,
     inhibits: [power_up, before_start, engine_start, takeoff_caution]}
  - {number: 51, text: '>AUTOPILOT', level: CAUTION, ata: 22, delay_s: 1, latching: no,
     condition: not on_ground and ap_engaged and (ap_lateral_mode == 0 or ap_vertical_mode == 0),
     inhibits: [power_up, before_start, engine_start, takeoff_caution],
     note: 'AP degraded: engaged without a roll or pitch mode (project reading of "AP degraded mode")'}
  - {number: 52, text: NO AUTOLAND, level: CAUTION, ata: 22, delay_s: 0, latching: no,
     condition: autoland_status == 1, inhibits: [power_up, before_start, engine_start, takeoff_caution]}
  - {number: 53, text: NO LAND 3, level: ADVISORY, ata: 22, delay_s: 0, latching: no, condition: autoland_status == 2}
  - {number: 54, per: fcc, text: 'FCC {U} ISOLATED', level: ADVISORY, ata: 22, delay_s: 0, latching: no,
     condition: 'fcc_{u}_isolated', note: 'text project: the channel out of step with the other two'}
  - {number: 57, per: fcc, text: 'FCC {U} FAIL', level: ADVISORY, ata: 22, delay_s: 2, latching: no,
     condition: 'fcc_{u}_fault', suppresses: ['FCC_{U}_ISOLATED'], note: 'text project: the channel''s bus is lost'}

  # ------------------------------------------------------------------ navigation, air data
  - {number: 60, per: irs, text: 'IRS {U}', level: ADVISORY, ata: 34, delay_s: 2, latching: no,
     condition: 'irs_{u}_fault', suppresses: ['IRS_{U}_ALIGN_FAULT', 'IRS_{U}_ATT_MODE']}
  - {number: 63, per: irs, text: 'IRS {U} ALIGN FAULT', level: ADVISORY, ata: 34, delay_s: 2, latching: no,
     condition: 'irs_{u}_align_fault', note: 'text project'}
  - {number: 66, per: irs, text: 'IRS {U} ATT MODE', level: ADVISORY, ata: 34, delay_s: 2, latching: no,
     condition: 'irs_{u}_att_mode and not on_ground', note: 'lost NAV in flight (text project)'}
  - {number: 69, text: '>IRS MOTION', level: ADVISORY, ata: 34, delay_s: 0, latching: no,
     condition: irs_l_motion or irs_c_motion or irs_r_motion}
  - {number: 70, per: adc, text: 'ADC {n}', level: ADVISORY, ata: 34, delay_s: 2, latching: no,
     condition: 'adc{n}_fault', note: 'text project'}
  - {number: 73, text: ALT DISAGREE, level: CAUTION, ata: 34, delay_s: 5, latching: no,
     condition: abs(adc1_altitude_ft - adc2_altitude_ft) > 200, note: 'captain (ADC 1) and F/O (ADC 2) differ > 200 ft for 5 s'}
  - {number: 74, text: IAS DISAGREE, level: CAUTION, ata: 34, delay_s: 5, latching: no,
     condition: abs(adc1_cas_kt - adc2_cas_kt) > 5, note: 'airspeeds differ > 5 kt for 5 s'}
  - {number: 75, per: fmc, text: '>FMC {SIDE}', level: ADVISORY, ata: 34, delay_s: 2, latching: no,
     condition: 'fmc_{u}_fault'}
  - {number: 77, text: '>FMC MASTER LOST', level: ADVISORY, ata: 34, delay_s: 2, latching: no,
     condition: fmc_master_count == 0, note: 'no valid FMC says it is the master (text project)'}
  - {number: 78, per: adc, text: 'HEAT P/S {S}', level: ADVISORY, ata: 30, delay_s: 2, latching: no,
     condition: 'adc{n}_probe_heat_fault', note: 'the ADC reports its probe heat failed'}

  # ------------------------------------------------------------------ fuel (the FCMCs' fuel_alerts word, or the EICAS's own check)
  - {number: 90, text: FUEL QTY LOW, level: CAUTION, ata: 28, delay_s: 10, latching: no,
     condition: 'fcmc_qty_low or min(fuel_main1_kg, fuel_main2_kg, fuel_main3_kg, fuel_main4_kg) <= 900',
     note: 'any main tank <= 900 kg (2,000 lb), from the FCMC or the tank quantities; delay unconfirmed'}
  - {number: 91, text: FUEL IMBAL 1-4, level: ADVISORY, ata: 28, delay_s: 30, latching: no,
     condition: fcmc_imbal_a or abs(fuel_main1_kg - fuel_main4_kg) > 1360, clear: abs(fuel_main1_kg - fuel_main4_kg) < 450,
     note: 'differ 1,360 kg (3,000 lb), clears below 450 kg (1,000 lb); delay unconfirmed'}
  - {number: 92, text: FUEL IMBAL 2-3, level: ADVISORY, ata: 28, delay_s: 30, latching: no,
     condition: fcmc_imbal_b or abs(fuel_main2_kg - fuel_main3_kg) > 2720, clear: abs(fuel_main2_kg - fuel_main3_kg) < 450,
     note: 'differ 2,720 kg (6,000 lb), clears below 450 kg; delay unconfirmed'}
  - {number: 93, per: engine, text: 'FUEL PRESS ENG {n}', level: CAUTION, ata: 28, delay_s: 5, latching: no,
     condition: 'fuel_press_eng{n}_low', note: 'suction feed; delay unconfirmed'}
  - {number: 97, text: '>X FEED CONFIG', level: ADVISORY, ata: 28, delay_s: 5, latching: no,
     condition: xfeed_config_fault, note: 'delay unconfirmed'}
  - {number: 98, text: FUEL LEAK, level: CAUTION, ata: 28, delay_s: 60, latching: yes,
     condition: fcmc_fuel_leak or (not on_ground and fuel_at_start_kg - fuel_on_board_kg - fuel_used_kg > 3500),
     note: 'the FCMC leak monitor (fcmc_node/fuel_management.py), or fuel on board vs fuel at engine start less fuel used; 3,500 kg is the A330 FWC threshold (unconfirmed for the 747); text project'}
  - {number: 102, text: FUEL JETT SYS, level: ADVISORY, ata: 28, delay_s: 5, latching: no,
     condition: fcmc_jett_sys, note: 'jettison system fault (FCMC); delay project'}
  - {number: 103, text: '>FUEL PUMP/VALVE', level: ADVISORY, ata: 28, delay_s: 5, latching: no,
     condition: fcmc_pump_disagree or fcmc_valve_disagree, note: 'a pump or valve against its command (FCMC); text and delay project'}
  - {number: 99, text: FMC FUEL DISAGREE, level: ADVISORY, ata: 28, delay_s: 30, latching: no,
     condition: abs(fmc_fuel_kg - fuel_on_board_kg) > 4080, note: 'FMC calculated vs totalizer differ 4,080 kg (9,000 lb); delay project'}
  - {number: 100, per: fcmc, text: 'FCMC {n} FAULT', level: ADVISORY, ata: 28, delay_s: 2, latching: no,
     condition: 'fcmc{n}_fault', note: 'text project'}

  # ------------------------------------------------------------------ GPWS, transponder (being built)
  - {number: 110, text: GND PROX SYS, level: ADVISORY, ata: 34, delay_s: 2, latching: no, condition: gpws_fault,
     note: 'GPWS alerts may not be available; the GPWS aurals are the GPWS own'}
  - {number: 120, per: xpdr, text: '>TRANSPONDER {U}', level: ADVISORY, ata: 34, delay_s: 2, latching: no,
     condition: 'xpdr_{u}_fault'}

  # ------------------------------------------------------------------ memos (placeholders)
  - {number: 150, text: PARK BRAKE SET, level: MEMO, ata: 32, delay_s: 0, latching: no, condition: park_brake_set}
  - {number: 151, text: SPEEDBRAKE ARMED, level: MEMO, ata: 27, delay_s: 0, latching: no, condition: speedbrake_armed}

  # ------------------------------------------------------------------ STATUS: one entry per LRU failure (maintenance)
  - {number: 200, per: irs, id: 'STATUS_IRS_{U}', text: 'IRS {U}', level: STATUS, ata: 34, unit: 'irs_{u}',
     delay_s: 2, condition: 'irs_{u}_fault'}
  - {number: 203, per: adc, id: 'STATUS_ADC_{n}', text: 'ADC {n}', level: STATUS, ata: 34, unit: 'adc_{n}',
     delay_s: 2, condition: 'adc{n}_fault'}
  - {number: 206, per: fcc, id: 'STATUS_FCC_{U}', text: 'FCC {U}', level: STATUS, ata: 22, unit: 'fcc_{u}',
     delay_s: 2, condition: 'fcc_{u}_fault or fcc_{u}_isolated'}
  - {number: 209, per: fmc, id: 'STATUS_FMC_{U}', text: 'FMC {U}', level: STATUS, ata: 34, unit: 'fmc_{u}',
     delay_s: 2, condition: 'fmc_{u}_fault'}
  - {number: 211, per: engine, id: 'STATUS_EEC_{n}', text: 'EEC {n}', level: STATUS, ata: 73, unit: 'eec_{n}',
     delay_s: 2, condition: 'eng{n}_eec_fault'}
  - {number: 215, id: STATUS_GPWS, text: GPWS, level: STATUS, ata: 34, unit: gpws, delay_s: 2, condition: gpws_fault}
  - {number: 216, per: fcmc, id: 'STATUS_FCMC_{n}', text: 'FCMC {n}', level: STATUS, ata: 28, unit: 'fcmc_{n}',
     delay_s: 2, condition: 'fcmc{n}_fault'}
  - {number: 218, per: xpdr, id: 'STATUS_XPDR_{U}', text: 'XPDR {U}', level: STATUS, ata: 34, unit: '{unit}',
     delay_s: 2, condition: 'xpdr_{u}_fault'}
