name: ADC 3 probe heat failure in the climb
description: the auxiliary pitot probe heater fails at 120 s; HEAT P/S AUX shows after its 2 s delay (the probe ices 60 s later).
tags: [adc, unit-failure]
flight: {aircraft: b744, route: WSSS/02C WMKK/32L, seed: 1, duration: 150s}
faults:
  - adc_3:heater_failure@120s
expect:
  - eicas: {message: HEAT P/S AUX, level: ADVISORY, within: 5s, after: adc_3:heater_failure}
  - no_autopilot_disconnect: true
