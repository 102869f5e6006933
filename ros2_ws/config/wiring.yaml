# The wiring table: every box (LRU), every bus, every analog line, and who reads what.
# Every node, the launcher, the fast-time engine and the recorder read this file;
# `./avionics graph` draws it; tests/test_wiring.py and avionics_bus checks it.
#
# equipment   a kind of box: what it transmits (label -> interval in ms) and which
#             input ports it has (port -> labels it reads from which kind of box)
# units       the boxes installed: their equipment, SDI and what feeds each port:
#             a list of sources, in order of preference among redundant ones
#             (select: best, the default) or all read side by side (select: each)
# channels    analog and pneumatic lines from the plant's sensors (not ARINC 429)
#
# Every unit transmits one bus, /a429/<unit>. A channel is /sensors/<channel>. A unit whose
# equipment has `radio: true` also transmits radio frames on /rf/<unit>.
# Periods and intervals are whole multiples of the base frame; a box's period is its
# fastest label's interval (so that no frame goes out empty).

base_frame_ms: 20
freshness_margin: 2.0          # a label is stale after max_interval * margin

channels:
  imu_l: &imu {fields: [dvel_x, dvel_y, dvel_z, dtheta_x, dtheta_y, dtheta_z], period_ms: 20}
  imu_c: *imu
  imu_r: *imu
  pitot_static_1: &pitot {fields: [total_pressure, static_pressure, total_air_temperature], period_ms: 40}
  pitot_static_2: *pitot
  pitot_static_3: *pitot
  fuel_probes:                     # capacitance probes (m^3) and densitometers (kg/m^3, 0 = none / uncovered)
    fields: [volume_1, volume_2, volume_3, volume_4, volume_5, volume_6, volume_7, volume_8,
             density_1, density_2, density_3, density_4, density_5, density_6, density_7, density_8]
    period_ms: 200

equipment:
  flight_model:
    role: plant
    description: flight-physics plant; owns /clock; votes the FCC commands; hosts the crew
    package: flight_model
    executable: flight_model_node
    period_ms: 20
    produces_channels: [imu_l, imu_c, imu_r, pitot_static_1, pitot_static_2, pitot_static_3, fuel_probes]
    inputs:                          # the voter's commands and the cockpit displays the crew reads
      commands:
        equipment: fcc
        labels: [roll_attitude_command, pitch_attitude_command, thrust_lever_1, thrust_lever_2,
                 thrust_lever_3, thrust_lever_4, fcc_status, fma]
        select: each                 # the voter needs every channel; the FMA for the phases and the crew
      inertial:                      # alignment (the gate hold), ground speed, vertical speed, position
        equipment: irs
        labels: [irs_discrete, ground_speed, inertial_vertical_velocity, present_position_latitude,
                 present_position_longitude]
        select: each
      air_data: {equipment: adc, labels: [computed_airspeed]}
      guidance:                      # the phase, the take-off flap, the speeds on the PFD / CDU
        equipment: fmc
        labels: [fmc_status, target_airspeed, v2, vr, vref, n1_limit, gross_weight]
      radio_altitude: {equipment: ra, labels: [radio_height]}
      ils: {equipment: ils, labels: [localizer_deviation, glideslope_deviation, runway_heading]}
      engines: {equipment: eec, labels: [n1_actual, eec_status], select: each}
      flaps: {equipment: sfcc, labels: [flap_lever]}
      gear: {equipment: lgciu, labels: [gear_status]}
      mcp: {equipment: mcp, labels: [mcp_discrete]}
      eicas: {equipment: eicas, labels: [eicas_status, eicas_warnings, eicas_line_1, eicas_line_2, eicas_line_3,
                                         eicas_line_4, eicas_line_5, eicas_line_6, eicas_line_7, eicas_line_8,
                                         eicas_line_9, eicas_line_10, eicas_line_11]}   # the upper EICAS page
      fuel_commands:                 # the fuel system obeys the FCMC whose master bit is set
        equipment: fcmc
        labels: [fuel_pump_commands, fuel_valve_commands]
        select: each

  # sensor boxes the plant models (their buses come from the flight_model process)
  ra:
    description: radio altimeter
    hosted_by: flight_model
    period_ms: 40
    transmits: {radio_height: 40}
  ils:
    description: ILS receiver (localizer and glideslope)
    hosted_by: flight_model
    period_ms: 40
    transmits: {localizer_deviation: 40, glideslope_deviation: 40, runway_heading: 200}
  dme:
    description: scanning DME interrogator
    hosted_by: flight_model
    period_ms: 100
    transmits: {dme_distance: 100, dme_frequency: 100}
  vor:
    description: VOR receiver
    hosted_by: flight_model
    period_ms: 80
    transmits: {vor_omnibearing: 80, vor_frequency: 240}
  eec:
    description: engine electronic control (one per engine)
    hosted_by: flight_model
    period_ms: 40
    transmits: {n1_actual: 40, n2_actual: 40, exhaust_gas_temperature: 40, fuel_flow: 80,
                oil_pressure: 80, oil_temperature: 160, oil_quantity: 160, eec_status: 160}
  sfcc:
    description: slat/flap control computer
    hosted_by: flight_model
    period_ms: 160
    transmits: {flap_angle: 160, flap_lever: 160}
  lgciu:
    description: landing gear control and interface unit
    hosted_by: flight_model
    period_ms: 80
    transmits: {gear_status: 80}
  mcp:
    description: mode control panel (the crew's autopilot and autothrottle switches)
    hosted_by: flight_model
    period_ms: 100
    transmits: {mcp_discrete: 100}
  fsib:
    description: fuel-system interface box (pump pressure, valve position and low-level float switches)
    hosted_by: flight_model
    period_ms: 200
    transmits: {fuel_pump_pressure: 200, fuel_valves_open: 200, fuel_valves_closed: 200, fuel_low_level: 200}
  bcu:
    description: brake control unit (autobrake, parking brake)
    hosted_by: flight_model
    period_ms: 100
    transmits: {autobrake_status: 100, brake_pressure: 100}

  irs:
    description: inertial reference unit (strapdown, baro-inertial)
    package: irs_node
    executable: irs_node
    period_ms: 20
    transmits: {present_position_latitude: 100, present_position_longitude: 100, ground_speed: 40,
                track_angle_true: 40, true_heading: 40, wind_speed: 100, wind_direction_true: 100,
                magnetic_heading: 40, drift_angle: 40, flight_path_angle: 40, pitch_angle: 20,
                roll_angle: 20, body_pitch_rate: 20, body_roll_rate: 20, body_yaw_rate: 20,
                body_longitudinal_acceleration: 20, body_lateral_acceleration: 20,
                body_normal_acceleration: 20, inertial_altitude: 40, inertial_vertical_velocity: 40,
                north_south_velocity: 100, east_west_velocity: 100, irs_discrete: 200}
    inputs:
      imu: {channel: true}
      air_data: {equipment: adc, labels: [pressure_altitude, true_airspeed]}
      position_entry: {equipment: fmc, labels: [set_latitude, set_longitude]}

  adc:
    description: air data computer
    package: adc_node
    executable: adc_node
    period_ms: 40
    transmits: {pressure_altitude: 40, baro_corrected_altitude: 40, mach: 80, computed_airspeed: 80,
                max_allowable_airspeed: 80, true_airspeed: 80, total_air_temperature: 400,
                altitude_rate: 40, static_air_temperature: 400, baro_correction: 80, adc_discrete: 120}
    inputs:
      pitot_static: {channel: true}

  fmc:
    description: flight management computer
    package: fmc_node
    executable: fmc_node
    period_ms: 60
    transmits: {fmc_latitude: 120, fmc_longitude: 120, set_latitude: 300, set_longitude: 300,
                distance_to_go: 120, time_to_go: 120, desired_track: 120, cross_track_distance: 60,
                vertical_deviation: 60, roll_command: 60, target_altitude: 120, target_airspeed: 120,
                target_mach: 60, target_vertical_speed: 120, gross_weight: 120, zero_fuel_weight: 600,
                actual_navigation_performance: 120, required_navigation_performance: 120,
                n1_limit: 120, vref: 600, v2: 600, vr: 600, v1: 600, fmc_status: 120,
                zero_fuel_cg: 600}
    inputs:
      inertial:
        equipment: irs
        labels: [present_position_latitude, present_position_longitude, ground_speed, track_angle_true,
                 true_heading, wind_speed, wind_direction_true, inertial_vertical_velocity,
                 north_south_velocity, east_west_velocity, irs_discrete]
      air_data:
        equipment: adc
        labels: [pressure_altitude, baro_corrected_altitude, computed_airspeed, mach, true_airspeed,
                 static_air_temperature, altitude_rate]
      dme: {equipment: dme, labels: [dme_distance, dme_frequency]}
      vor: {equipment: vor, labels: [vor_omnibearing, vor_frequency]}
      fuel: {equipment: fcmc, labels: [fuel_on_board, gross_weight]}
      engines: {equipment: eec, labels: [fuel_flow, n1_actual], select: each}

  fcc:
    description: flight control computer (autopilot, flight director, autothrottle)
    package: fcc_node
    executable: fcc_node
    period_ms: 40
    transmits: {roll_attitude_command: 80, pitch_attitude_command: 80, thrust_lever_1: 40,
                thrust_lever_2: 40, thrust_lever_3: 40, thrust_lever_4: 40, fma: 40, fcc_status: 40}
    inputs:
      inertial:
        equipment: irs
        labels: [pitch_angle, roll_angle, true_heading, track_angle_true, ground_speed, drift_angle,
                 body_pitch_rate, body_roll_rate, body_yaw_rate, body_normal_acceleration,
                 inertial_vertical_velocity, flight_path_angle, irs_discrete]
      air_data:
        equipment: adc
        labels: [computed_airspeed, mach, baro_corrected_altitude, pressure_altitude, altitude_rate,
                 true_airspeed, max_allowable_airspeed]
      guidance:
        equipment: fmc
        labels: [roll_command, target_altitude, target_airspeed, target_mach, target_vertical_speed,
                 vertical_deviation, cross_track_distance, desired_track, distance_to_go, n1_limit,
                 vref, v2, vr, fmc_status]
      radio_altitude: {equipment: ra, labels: [radio_height]}
      ils: {equipment: ils, labels: [localizer_deviation, glideslope_deviation, runway_heading]}
      engines: {equipment: eec, labels: [n1_actual, eec_status], select: each}
      flaps: {equipment: sfcc, labels: [flap_angle, flap_lever]}
      gear: {equipment: lgciu, labels: [gear_status]}
      mcp: {equipment: mcp, labels: [mcp_discrete]}
      cross_channel:
        equipment: fcc
        labels: [roll_attitude_command, pitch_attitude_command, thrust_lever_1, thrust_lever_2,
                 thrust_lever_3, thrust_lever_4, fma, fcc_status]
        select: each

  eicas:
    description: engine indicating and crew alerting system
    package: eicas_node
    executable: eicas_node
    period_ms: 100
    transmits: {eicas_warnings: 100, eicas_cautions: 100, eicas_status: 100, eicas_status_entry: 100, eicas_status_time: 100,
                eicas_line_1: 100, eicas_line_2: 100, eicas_line_3: 100, eicas_line_4: 100, eicas_line_5: 100, eicas_line_6: 100,
                eicas_line_7: 100, eicas_line_8: 100, eicas_line_9: 100, eicas_line_10: 100, eicas_line_11: 100,
                eicas_n1_1: 100, eicas_n1_2: 100, eicas_n1_3: 100, eicas_n1_4: 100,
                eicas_n2_1: 100, eicas_n2_2: 100, eicas_n2_3: 100, eicas_n2_4: 100,
                eicas_egt_1: 100, eicas_egt_2: 100, eicas_egt_3: 100, eicas_egt_4: 100,
                eicas_ff_1: 100, eicas_ff_2: 100, eicas_ff_3: 100, eicas_ff_4: 100,
                eicas_oil_press_1: 100, eicas_oil_press_2: 100, eicas_oil_press_3: 100, eicas_oil_press_4: 100,
                eicas_oil_temp_1: 100, eicas_oil_temp_2: 100, eicas_oil_temp_3: 100, eicas_oil_temp_4: 100,
                eicas_oil_qty_1: 100, eicas_oil_qty_2: 100, eicas_oil_qty_3: 100, eicas_oil_qty_4: 100}
    inputs:
      engines:
        equipment: eec
        labels: [n1_actual, n2_actual, exhaust_gas_temperature, fuel_flow, oil_pressure,
                 oil_temperature, oil_quantity, eec_status]
        select: each
      inertial: {equipment: irs, labels: [irs_discrete, pitch_angle], select: each}
      air_data:
        equipment: adc
        labels: [adc_discrete, computed_airspeed, baro_corrected_altitude, max_allowable_airspeed]
        select: each
      autoflight:
        equipment: fcc
        labels: [fma, fcc_status, thrust_lever_1, thrust_lever_2, thrust_lever_3, thrust_lever_4]
        select: each
      guidance: {equipment: fmc, labels: [fmc_status, v1, gross_weight, zero_fuel_weight], select: each}
      radio_altitude: {equipment: ra, labels: [radio_height]}
      gpws: {equipment: gpws, labels: [gpws_discrete, gpws_alerts, gpws_status]}
      fuel: {equipment: fcmc, labels: [fcmc_status, fuel_warnings, fuel_on_board, fuel_alerts], select: each}
      transponder: {equipment: xpdr, labels: [xpdr_status], select: each}
      flaps: {equipment: sfcc, labels: [flap_lever]}
      gear: {equipment: lgciu, labels: [gear_status]}

  gpws:
    description: ground proximity warning computer (EGPWS)
    package: gpws_node
    executable: gpws_node
    period_ms: 100
    transmits: {gpws_discrete: 100, gpws_alerts: 100, gpws_status: 200}
    inputs:
      radio_altitude: {equipment: ra, labels: [radio_height]}
      air_data: {equipment: adc, labels: [computed_airspeed, baro_corrected_altitude, altitude_rate]}
      inertial:
        equipment: irs
        labels: [roll_angle, inertial_vertical_velocity, present_position_latitude,
                 present_position_longitude, ground_speed, track_angle_true]
      ils: {equipment: ils, labels: [glideslope_deviation, localizer_deviation]}
      flaps: {equipment: sfcc, labels: [flap_lever]}
      gear: {equipment: lgciu, labels: [gear_status]}

  fcmc:
    description: fuel control and monitoring computer
    package: fcmc_node
    executable: fcmc_node
    period_ms: 200
    transmits: {fuel_on_board: 200, zero_fuel_weight: 200, gross_weight: 200,
                center_of_gravity: 200, fuel_warnings: 400, fcmc_status: 400, fuel_alerts: 400,
                fuel_pump_commands: 200, fuel_valve_commands: 200, tank_quantity_1: 400, tank_quantity_2: 400,
                tank_quantity_3: 400, tank_quantity_4: 400, tank_quantity_5: 400, tank_quantity_6: 400,
                tank_quantity_7: 400, tank_quantity_8: 400, fuel_used: 400, fuel_to_remain: 1000,
                jettison_time_to_go: 1000, zero_fuel_cg: 400}
    inputs:
      fuel_probes: {channel: true}
      engines: {equipment: eec, labels: [fuel_flow], select: each}
      entries: {equipment: fmc, labels: [zero_fuel_weight, zero_fuel_cg]}
      fuel_system: {equipment: fsib, labels: [fuel_pump_pressure, fuel_valves_open, fuel_valves_closed, fuel_low_level]}
      air_data: {equipment: adc, labels: [pressure_altitude]}
      inertial: {equipment: irs, labels: [pitch_angle]}
      flaps: {equipment: sfcc, labels: [flap_angle]}
      gear: {equipment: lgciu, labels: [gear_status]}
      cross_channel: {equipment: fcmc, labels: [fcmc_status]}   # the other FCMC: master / standby

  xpdr:
    description: ATC transponder (Mode A/C/S, ADS-B out); its radio frames go out on /rf/<unit>
    package: xpdr_node
    executable: xpdr_node
    radio: true
    period_ms: 200
    transmits: {beacon_code: 200, xpdr_status: 200}
    inputs:
      air_data: {equipment: adc, labels: [pressure_altitude, computed_airspeed, mach, true_airspeed,
                                          altitude_rate, baro_correction]}
      inertial:
        equipment: irs
        labels: [present_position_latitude, present_position_longitude, ground_speed,
                 track_angle_true, inertial_vertical_velocity, roll_angle, magnetic_heading]
      guidance: {equipment: fmc, labels: [target_altitude]}     # BDS 4,0 FMS selected altitude
      gear: {equipment: lgciu, labels: [gear_status]}           # weight on wheels: on ground

  fdr:
    role: recorder
    description: flight data recorder; records every bus, channel and truth topic to MCAP
    package: fdr_node
    executable: fdr_node

units:
  flight_model:
    equipment: flight_model
    inputs:
      commands: [fcc_l, fcc_c, fcc_r]
      inertial: [irs_l, irs_c, irs_r]
      air_data: [adc_1, adc_3, adc_2]
      guidance: [fmc_l, fmc_r]
      radio_altitude: [ra_1, ra_3, ra_2]
      ils: [ils_1, ils_3, ils_2]
      engines: [eec_1, eec_2, eec_3, eec_4]
      flaps: [sfcc_1]
      gear: [lgciu_1]
      mcp: [mcp_1]
      eicas: [eicas]
      fuel_commands: [fcmc_1, fcmc_2]
  ra_1: {equipment: ra, sdi: 1}
  ra_2: {equipment: ra, sdi: 2}
  ra_3: {equipment: ra, sdi: 3}
  ils_1: {equipment: ils, sdi: 1}
  ils_2: {equipment: ils, sdi: 2}
  ils_3: {equipment: ils, sdi: 3}
  dme_1: {equipment: dme, sdi: 0}
  dme_2: {equipment: dme, sdi: 0}
  vor_1: {equipment: vor, sdi: 1}
  vor_2: {equipment: vor, sdi: 2}
  eec_1: {equipment: eec, sdi: 0}
  eec_2: {equipment: eec, sdi: 0}
  eec_3: {equipment: eec, sdi: 0}
  eec_4: {equipment: eec, sdi: 0}
  sfcc_1: {equipment: sfcc, sdi: 1}
  lgciu_1: {equipment: lgciu, sdi: 1}
  mcp_1: {equipment: mcp, sdi: 1}
  bcu_1: {equipment: bcu, sdi: 1}

  irs_l: {equipment: irs, sdi: 1, inputs: {imu: imu_l, air_data: [adc_1, adc_3], position_entry: [fmc_l, fmc_r]}}
  irs_c: {equipment: irs, sdi: 3, inputs: {imu: imu_c, air_data: [adc_3, adc_1], position_entry: [fmc_l, fmc_r]}}
  irs_r: {equipment: irs, sdi: 2, inputs: {imu: imu_r, air_data: [adc_2, adc_3], position_entry: [fmc_r, fmc_l]}}

  adc_1: {equipment: adc, sdi: 1, inputs: {pitot_static: pitot_static_1}}
  adc_2: {equipment: adc, sdi: 2, inputs: {pitot_static: pitot_static_2}}
  adc_3: {equipment: adc, sdi: 3, inputs: {pitot_static: pitot_static_3}}

  fmc_l:
    equipment: fmc
    sdi: 1
    inputs:
      inertial: [irs_l, irs_c, irs_r]
      air_data: [adc_1, adc_3, adc_2]
      dme: [dme_1, dme_2]
      vor: [vor_1, vor_2]
      fuel: [fcmc_1, fcmc_2]
      engines: [eec_1, eec_2, eec_3, eec_4]
  fmc_r:
    equipment: fmc
    sdi: 2
    inputs:
      inertial: [irs_r, irs_c, irs_l]
      air_data: [adc_2, adc_3, adc_1]
      dme: [dme_2, dme_1]
      vor: [vor_2, vor_1]
      fuel: [fcmc_2, fcmc_1]
      engines: [eec_1, eec_2, eec_3, eec_4]

  fcc_l:
    equipment: fcc
    sdi: 1
    inputs:
      inertial: [irs_l, irs_c, irs_r]
      air_data: [adc_1, adc_3, adc_2]
      guidance: [fmc_l, fmc_r]
      radio_altitude: [ra_1, ra_3, ra_2]
      ils: [ils_1, ils_3, ils_2]
      engines: [eec_1, eec_2, eec_3, eec_4]
      flaps: [sfcc_1]
      gear: [lgciu_1]
      mcp: [mcp_1]
      cross_channel: [fcc_c, fcc_r]
  fcc_c:
    equipment: fcc
    sdi: 3
    inputs:
      inertial: [irs_c, irs_l, irs_r]
      air_data: [adc_3, adc_1, adc_2]
      guidance: [fmc_l, fmc_r]
      radio_altitude: [ra_3, ra_1, ra_2]
      ils: [ils_3, ils_1, ils_2]
      engines: [eec_1, eec_2, eec_3, eec_4]
      flaps: [sfcc_1]
      gear: [lgciu_1]
      mcp: [mcp_1]
      cross_channel: [fcc_l, fcc_r]
  fcc_r:
    equipment: fcc
    sdi: 2
    inputs:
      inertial: [irs_r, irs_c, irs_l]
      air_data: [adc_2, adc_3, adc_1]
      guidance: [fmc_l, fmc_r]       # the FMC master source selector (L): see fcc_node/core.py
      radio_altitude: [ra_2, ra_3, ra_1]
      ils: [ils_2, ils_3, ils_1]
      engines: [eec_1, eec_2, eec_3, eec_4]
      flaps: [sfcc_1]
      gear: [lgciu_1]
      mcp: [mcp_1]
      cross_channel: [fcc_l, fcc_c]

  eicas:
    equipment: eicas
    sdi: 0
    inputs:
      engines: [eec_1, eec_2, eec_3, eec_4]
      inertial: [irs_l, irs_c, irs_r]
      air_data: [adc_1, adc_2, adc_3]
      autoflight: [fcc_l, fcc_c, fcc_r]
      guidance: [fmc_l, fmc_r]
      radio_altitude: [ra_1, ra_3, ra_2]
      gpws: [gpws]
      fuel: [fcmc_1, fcmc_2]
      transponder: [xpdr_1]
      flaps: [sfcc_1]
      gear: [lgciu_1]

  gpws:
    equipment: gpws
    sdi: 0
    inputs:
      radio_altitude: [ra_1, ra_2, ra_3]
      air_data: [adc_1, adc_2, adc_3]
      inertial: [irs_l, irs_c, irs_r]
      ils: [ils_1, ils_2, ils_3]
      flaps: [sfcc_1]
      gear: [lgciu_1]

  fsib_1: {equipment: fsib, sdi: 0}
  fcmc_1: {equipment: fcmc, sdi: 1, inputs: {fuel_probes: fuel_probes, engines: [eec_1, eec_2, eec_3, eec_4], entries: [fmc_l, fmc_r],
                                             fuel_system: [fsib_1], air_data: [adc_1, adc_3, adc_2], inertial: [irs_l, irs_c, irs_r],
                                             flaps: [sfcc_1], gear: [lgciu_1], cross_channel: [fcmc_2]}}
  fcmc_2: {equipment: fcmc, sdi: 2, inputs: {fuel_probes: fuel_probes, engines: [eec_1, eec_2, eec_3, eec_4], entries: [fmc_r, fmc_l],
                                             fuel_system: [fsib_1], air_data: [adc_2, adc_3, adc_1], inertial: [irs_r, irs_c, irs_l],
                                             flaps: [sfcc_1], gear: [lgciu_1], cross_channel: [fcmc_1]}}

  xpdr_1: {equipment: xpdr, sdi: 1, inputs: {air_data: [adc_1, adc_2], inertial: [irs_l, irs_r],
                                             guidance: [fmc_l, fmc_r], gear: [lgciu_1]}}
  # the second transponder: the crew selects one, the other stays in standby
  xpdr_2: {equipment: xpdr, sdi: 2, inputs: {air_data: [adc_2, adc_1], inertial: [irs_r, irs_l],
                                             guidance: [fmc_r, fmc_l], gear: [lgciu_1]}}

  fdr: {equipment: fdr}
