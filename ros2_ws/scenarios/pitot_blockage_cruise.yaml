name: ADC 2 pitot blockage in the cruise
description: >
  ADC 2's pitot tube blocks at 600 s, level in the cruise: its CAS reads right until the
  descent begins (about 800 s), then acts as an altimeter; the air-data disagreement
  caution follows.
flight: {aircraft: b744, route: WSSS/02C WMKK/32L, seed: 1, duration: 900s}
faults:
  - adc_2:pitot_blockage@600s
expect:
  - eicas: {message: IAS DISAGREE, level: CAUTION, within: 300s, after: adc_2:pitot_blockage}
  - no_autopilot_disconnect: true
