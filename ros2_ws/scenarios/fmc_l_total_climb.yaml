name: the master FMC fails in the climb
description: FMC-L fails at 120 s; >FMC LEFT shows, the FCCs take their guidance from FMC-R and the autopilot stays in.
tags: [fmc, unit-failure]
flight: {aircraft: b744, route: WSSS/02C WMKK/32L, seed: 1, duration: 180s}
faults:
  - fmc_l:total@120s
expect:
  - eicas: {message: ">FMC LEFT", level: ADVISORY, within: 5s, after: fmc_l:total}
  - no_autopilot_disconnect: true
  - not_isolated: [fcc_l, fcc_c, fcc_r]
