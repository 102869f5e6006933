name: ADC 1 bus babbles in the climb
description: every word of ADC-1 carries bad parity from 300 s (a bus-level failure); the receivers reject them and go to the other ADCs, and the flight is not disturbed.
tags: [adc, bus-failure]
flight: {aircraft: b744, route: WSSS/02C WMKK/32L, seed: 1, duration: 180s}
faults:
  - adc_1:babble@120s
expect:
  - no_autopilot_disconnect: true
  - not_isolated: [fcc_l, fcc_c, fcc_r]
  - no_eicas: [WARNING]
