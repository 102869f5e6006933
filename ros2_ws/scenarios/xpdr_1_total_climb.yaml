name: the active transponder fails in the climb
description: XPDR-1 fails at 120 s; >TRANSPONDER L (advisory) after its 2 s delay.
tags: [xpdr, unit-failure]
flight: {aircraft: b744, route: WSSS/02C WMKK/32L, seed: 1, duration: 140s}
faults:
  - xpdr_1:total@120s
expect:
  - eicas: {message: ">TRANSPONDER L", level: ADVISORY, within: 5s, after: xpdr_1:total}
  - no_autopilot_disconnect: true
