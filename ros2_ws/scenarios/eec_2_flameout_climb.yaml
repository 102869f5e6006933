name: engine 2 flames out in the climb
description: engine 2 flames out at 120 s; ENG 2 FAIL (caution) within a second, the other three climb on.
tags: [eec, unit-failure, quick]
flight: {aircraft: b744, route: WSSS/02C WMKK/32L, seed: 1, duration: 130s}
faults:
  - eec_2:flameout@120s
expect:
  - eicas: {message: ENG 2 FAIL, level: CAUTION, within: 2s, after: eec_2:flameout}
  - no_autopilot_disconnect: true
