# Proposed changes to ros2_ws/config/wiring.yaml for the fuel system, as a merge patch:
# mappings merge into the existing ones key by key, lists and scalars replace.
# fcmc_node.proposal.proposed_wiring() applies it to today's file and loads the result.
channels:
  fuel_probes:
    fields: [volume_1, volume_2, volume_3, volume_4, volume_5, volume_6, volume_7, volume_8,
             density_1, density_2, density_3, density_4, density_5, density_6, density_7, density_8]
    period_ms: 200
equipment:
  flight_model:
    inputs:
      fuel_commands:               # the fuel system obeys the FCMC whose master bit is set
        equipment: fcmc
        labels: [fuel_pump_commands, fuel_valve_commands]
        select: each
  fsib:
    description: fuel-system interface box (pump pressure switches, valve position switches, low-level float switches)
    hosted_by: flight_model
    period_ms: 200
    transmits: {fuel_pump_pressure: 200, fuel_valves_open: 200, fuel_valves_closed: 200, fuel_low_level: 200}
  fcmc:
    transmits: {fuel_on_board: 200, zero_fuel_weight: 200, gross_weight: 200, center_of_gravity: 200,
                fuel_warnings: 400, fcmc_status: 400, fuel_alerts: 400, fuel_pump_commands: 200,
                fuel_valve_commands: 200, tank_quantity_1: 400, tank_quantity_2: 400, tank_quantity_3: 400,
                tank_quantity_4: 400, tank_quantity_5: 400, tank_quantity_6: 400, tank_quantity_7: 400,
                tank_quantity_8: 400, fuel_used: 400, fuel_to_remain: 1000, jettison_time_to_go: 1000,
                zero_fuel_cg: 400}
    inputs:
      entries: {equipment: fmc, labels: [zero_fuel_weight, zero_fuel_cg]}
      fuel_system: {equipment: fsib, labels: [fuel_pump_pressure, fuel_valves_open, fuel_valves_closed, fuel_low_level]}
      air_data: {equipment: adc, labels: [pressure_altitude]}
      inertial: {equipment: irs, labels: [pitch_angle]}
      flaps: {equipment: sfcc, labels: [flap_angle]}
      gear: {equipment: lgciu, labels: [gear_status]}
      cross_channel: {equipment: fcmc, labels: [fcmc_status]}
  fmc:
    transmits: {zero_fuel_cg: 600}
units:
  flight_model: {inputs: {fuel_commands: [fcmc_1, fcmc_2]}}
  fsib_1: {equipment: fsib, sdi: 0}
  fcmc_1:
    inputs: {fuel_system: [fsib_1], air_data: [adc_1, adc_3, adc_2], inertial: [irs_l, irs_c, irs_r],
             flaps: [sfcc_1], gear: [lgciu_1], cross_channel: [fcmc_2]}
  fcmc_2:
    inputs: {fuel_system: [fsib_1], air_data: [adc_2, adc_3, adc_1], inertial: [irs_r, irs_c, irs_l],
             flaps: [sfcc_1], gear: [lgciu_1], cross_channel: [fcmc_1]}
