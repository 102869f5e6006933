# Proposed `fuel_system:` section for ros2_ws/aircraft/b744.yaml (747-400, CF6-80C2B1F, with
# the horizontal stabiliser tank). Until the integrator adds it there, the FCMC core and the
# tests read it from here (fcmc_node.fuel_management.load_layout). Schema:
# flight_model/fuel_system.py (build_layout). Page numbers: FCOM D6-30151-400 and the airline
# ATA 26/28 training manual as quoted in GitHub Gakugaku87/747-400 docs/overhaul/notes/ATA-28.md
# (reference /work/shared/reference/fuel.md).
type: b744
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
