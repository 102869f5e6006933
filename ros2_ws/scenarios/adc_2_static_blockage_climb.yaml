name: ADC 2 static port blocked in the climb
description: ADC-2's static port blocks at 120 s in the climb; its altitude freezes, and ALT DISAGREE (ADC 1 against ADC 2 over 200 ft for 5 s) follows within a minute.
tags: [adc, unit-failure]
flight: {aircraft: b744, route: WSSS/02C WMKK/32L, seed: 1, duration: 220s}
faults:
  - adc_2:static_blockage@120s
expect:
  - eicas: {message: ALT DISAGREE, level: CAUTION, within: 60s, after: adc_2:static_blockage}
  - no_autopilot_disconnect: true
