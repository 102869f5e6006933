name: GPWS computer failure in the climb
description: the GPWS fails at 120 s; GND PROX SYS (advisory) after its 2 s delay and no GPWS aural.
tags: [gpws, unit-failure]
flight: {aircraft: b744, route: WSSS/02C WMKK/32L, seed: 1, duration: 140s}
faults:
  - gpws:total@120s
expect:
  - eicas: {message: GND PROX SYS, level: ADVISORY, within: 5s, after: gpws:total}
  - no_gpws: true
  - no_autopilot_disconnect: true
