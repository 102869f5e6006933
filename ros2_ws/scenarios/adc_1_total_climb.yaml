name: ADC 1 computer failure in the climb
description: ADC-1 sends every label as failure warning from 300 s; the ADC 1 advisory follows, FCC-L falls back to another ADC.
tags: [adc, unit-failure, quick]
flight: {aircraft: b744, route: WSSS/02C WMKK/32L, seed: 1, duration: 140s}
faults:
  - adc_1:total@120s
expect:
  - eicas: {message: ADC 1, level: ADVISORY, within: 5s, after: adc_1:total}
  - no_autopilot_disconnect: true
  - not_isolated: [fcc_l, fcc_c, fcc_r]
