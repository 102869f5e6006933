name: FCC L bus goes silent in the climb
description: FCC-L stops transmitting at 120 s (power loss at the bus, a bus-level failure); the others isolate it as lost 0.5 s after its last word.
tags: [fcc, bus-failure, quick]
flight: {aircraft: b744, route: WSSS/02C WMKK/32L, seed: 1, duration: 130s}
faults:
  - fcc_l:silent@120s
expect:
  - isolated: {unit: fcc_l, within: 2s, after: fcc_l:silent}
  - not_isolated: [fcc_c, fcc_r]
  - no_autopilot_disconnect: true
