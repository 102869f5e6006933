# FCMC (the 747-400's FSMC/FJCC logic with the crew's fuel procedures) for the b744 layout in
# fuel_layouts/b744.yaml. Loaded and checked by fcmc_node.fuel_management.load_schedule.
# FCOM = 747-400 FCOM D6-30151-400, ATA = airline ATA 26/28 training manual, both as quoted
# in GitHub Gakugaku87/747-400 docs/overhaul/notes/ATA-28.md (reference fuel.md, eicas.md).
type: b744
logic: b744
source: >-
  Sequence: FCOM 12.20 p.1464-1468 and NP p.119-136; xfeed 2/3 logic ATA p.461-463; reserve
  transfer FCOM p.1464/1467; HST transfer FCOM p.1466; jet-pump scavenge FCOM p.1454 and ATA
  p.512; jettison FCOM p.1468-1470, ATA p.540. Alerts: FCOM 12.30 p.1473-1479. The crew's
  switch actions (CTR pumps, STAB pumps, tank-to-engine) are carried out by the FCMC after
  crew_delay_s, as the scripted crew flies the rest of the procedures.
zfw_cg_default_mac: 0.25      # used while no zero-fuel CG is received (estimated mid-envelope)
tank_filter_s: 5              # per-tank quantity smoothing (estimated; lag 5 s x the transfer rate)
fob_filter_s: 30              # FOB + fuel used smoothing (complementary: no lag on FOB)
crew_delay_s: 10              # the crew answers an advisory after this long (estimated)
sequence:
  ctr_pumps_on_min_kg: 7700       # FCOM p.1465: CTR L/R ON before start if CWT >= 7,700 kg
  ctr_low_climb_kg: 3200          # FCOM p.1474: >FUEL LOW CTR about 3,200 kg in climb (pitch >= 5 deg)
  ctr_low_cruise_kg: 1300         # ... about 1,300 kg in cruise
  ctr_override_cruise_kg: 1800    # >FUEL OVD CTR: pumps off with CWT >= 1,800 kg in cruise
  climb_pitch_deg: 5.0            # NP p.133-134: climb / cruise split
  takeoff_flap_low_deg: 7.5       # ATA p.461: flaps outside 0-7.5 and 22.5-30 units = take-off range
  takeoff_flap_high_deg: 22.5
  xfeed23_close_delay_s: 40       # ATA p.461: flaps in the take-off range on the ground > 40 s
  ctr_pump_lp_delay_s: 3          # FSMC runs O/J 2/3 when a CWT pump shows low pressure (delay estimated)
  hst_transfer_ctr_max_kg: 36470  # FCOM p.1466: HST to CWT with CWT <= 36,470 kg
  hst_pumps_on_min_kg: 500        # FCOM p.1475: >FUEL PMP STB with HST >= 500 kg
  hst_empty_kg: 50                # estimated: the crew switches STAB off once it is empty
  scavenge_main_below_kg: 27200   # FCOM p.1454: jet pumps once main 2 or 3 < about 27,200 kg
  scavenge_ctr_below_kg: 1814     # ATA p.512: CWT bottom float valve open below about 4,000 lb
  reserve_transfer_main_kg: 18200 # FCOM p.1464: main 2 or 3 down to about 18,200 kg, in flight
jettison:
  rate_kg_s: 40                   # unconfirmed (not published): the layout's two nozzles at 20 kg/s
  time_refine_s: 90               # FCOM p.1468: time estimate from the measured rate after 90 s
  main_balance_kg: 1814           # ATA p.540: only the fuller of mains 2/3 pumps while they differ > 4,000 lb
  main_transfer_at_kg: 9072       # FCOM p.1469: main 2 or 3 at 20,000 lb -> main 1/4 transfer valves
  reserve_transfer_at_kg: 18140   # FCOM p.1469
  pump_margin_kg: 100             # estimated: a jettison pump stops this far above its pick-up
  fob_filter_s: 2                 # FOB smoothing while jettisoning (estimated); the stop leads by it
alerts:
  qty_low: {tanks: [main_1, main_2, main_3, main_4], set_kg: 900, clear_kg: 1000}   # FCOM p.1477 (clear estimated)
  imbalance:                      # FCOM p.1473
    - {name: imbal_1_4, a: [main_1], b: [main_4], set_kg: 1360, clear_kg: 450, after_tank_to_engine: false}
    - {name: imbal_2_3, a: [main_2], b: [main_3], set_kg: 2720, clear_kg: 450, after_tank_to_engine: false}
    - {name: imbalance, a: [main_2, main_3], b: [main_1, main_4], set_kg: 2720, clear_kg: 450, after_tank_to_engine: true}
  xfeed_config:                   # FCOM p.1479 (unequal margin and persistence estimated)
    outboard: [xfeed_1, xfeed_4]
    inboard: [xfeed_2, xfeed_3]
    pairs: [[main_1, main_2], [main_4, main_3]]
    unequal_kg: 500
    persistence_s: 10
  tank_to_engine: {pairs: [[main_2, main_1], [main_3, main_4]]}   # FCOM p.1477: main 2 <= main 1 or main 3 <= main 4
  low_level_persistence_s: 30     # estimated (float switches slosh)
  press_eng_persistence_s: 2      # estimated
  pump_disagree_s: 5              # estimated: spin-up and switch delay
  pump_covered_margin_kg: 300     # estimated: a pump is expected to make pressure this far above its pick-up
  valve_disagree_margin_s: 6      # travel + 6 s: 10 s for the reserve valves (ATA p.498)
leak:
  window_s: 600
  window_floor_kg: 150
  cumulative_floor_kg: 300
  k_sigma: 5.0
  persistence_s: 120
  settle_s: 120
  sample_s: 10
  fuel_flow_sigma: 0.0            # the plant's EEC fuel flow carries no error; a real flowmeter's ~1 % goes here
