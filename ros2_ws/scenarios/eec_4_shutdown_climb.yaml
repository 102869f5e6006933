name: engine 4 shut down in the climb
description: engine 4 is shut down at 120 s; >ENG 4 SHUTDOWN (caution) after its 0.5 s delay.
tags: [eec, unit-failure]
flight: {aircraft: b744, route: WSSS/02C WMKK/32L, seed: 1, duration: 140s}
faults:
  - eec_4:shutdown@120s
expect:
  - eicas: {message: ">ENG 4 SHUTDOWN", level: CAUTION, within: 2s, after: eec_4:shutdown}
  - no_autopilot_disconnect: true
