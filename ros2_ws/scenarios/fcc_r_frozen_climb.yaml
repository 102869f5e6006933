name: FCC R command lane freezes in the climb
description: FCC-R's attitude and lever commands repeat their last values from 300 s; as the climb goes on the other two isolate it.
tags: [fcc, unit-failure]
flight: {aircraft: b744, route: WSSS/02C WMKK/32L, seed: 1, duration: 220s}
faults:
  - fcc_r:frozen@120s
expect:
  - isolated: {unit: fcc_r, within: 60s, after: fcc_r:frozen}
  - not_isolated: [fcc_l, fcc_c]
  - no_autopilot_disconnect: true
