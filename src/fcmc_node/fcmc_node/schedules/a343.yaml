# FCMC (A340-300 FCMS: transfers and CG control) for the a343 layout in fuel_layouts/a343.yaml.
# Loaded and checked by fcmc_node.fuel_management.load_schedule. The CG-control figures are
# the A330 FCOM 1.28.10 text (reference fuel.md), taken as the same principle on the A340:
# the A340 numbers are unconfirmed.
type: a343
logic: a343
source: >-
  Reference fuel.md (aviaddicts A340 wiki; A330 FCOM 1.28.10 as quoted there). Feed: engines
  always from the inner tanks, main pump per engine, standby pump when the main one shows low
  pressure. Centre transfer keeps the inners between full - 2,000 kg and full. CG control from
  climb through FL255 until below FL245 or 35 min to destination; aft transfer needs inners
  > 6,250 kg; forward transfer at the target (stops 0.5 % forward of it), when an inner tank
  falls to 4,000 kg (refills to 5,000 kg), and at the end of cruise (empties the trim tank);
  outer tanks by gravity last, when an inner tank reaches 4,000 kg (unconfirmed). The
  weight-dependent target table is estimated (no A340 figures at hand).
zfw_cg_default_mac: 0.27
tank_filter_s: 5
fob_filter_s: 30
crew_delay_s: 10
sequence:
  ctr_transfer_start_below_full_kg: 2000
  ctr_transfer_stop_below_full_kg: 200    # estimated: the inner-tank overflow margin
  ctr_empty_kg: 50                         # estimated
  standby_pump_delay_s: 2                  # estimated
  cg_control_on_ft: 25500
  cg_control_off_ft: 24500
  cg_control_end_time_to_destination_s: 2100
  aft_transfer_min_inner_kg: 6250
  aft_source_ctr_min_kg: 500               # estimated: aft transfer from the centre while it holds fuel
  forward_start_margin_mac: 0.001          # estimated: no forward transfer right after the aft stop
  forward_stop_below_target_mac: 0.005
  inner_low_forward_kg: 4000
  inner_refill_kg: 5000
  outer_transfer_inner_kg: 4000
  trim_full_margin_kg: 100                 # estimated
  trim_empty_kg: 50                        # estimated
cg_target_mac:                             # [gross weight kg, target CG fraction of MAC]: estimated
  - [150000, 0.37]
  - [275000, 0.35]
alerts:
  qty_low: {tanks: [inner_left, inner_right], set_kg: 1640, clear_kg: 1740}   # unconfirmed (A330 WING TK LO LVL)
  imbalance:
    - {name: inner_imbalance, a: [inner_left], b: [inner_right], set_kg: 3000, clear_kg: 450, after_tank_to_engine: false}  # unconfirmed
  low_level_persistence_s: 30
  press_eng_persistence_s: 2
  pump_disagree_s: 5
  pump_covered_margin_kg: 300
  valve_disagree_margin_s: 6
leak:
  window_s: 600
  window_floor_kg: 150
  cumulative_floor_kg: 300
  k_sigma: 5.0
  persistence_s: 120
  settle_s: 120
  sample_s: 10
  fuel_flow_sigma: 0.0
