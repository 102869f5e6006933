# Proposed `fuel_system:` section for ros2_ws/aircraft/a343.yaml (A340-300, CFM56-5C, no
# additional centre tank, no jettison system). Schema: flight_model/fuel_system.py. Sources:
# reference /work/shared/reference/fuel.md (aviaddicts A340 wiki, A330 FCOM 1.28 as the
# closest public description of the FCMS; A340 numbers there are marked unconfirmed).
type: a343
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
