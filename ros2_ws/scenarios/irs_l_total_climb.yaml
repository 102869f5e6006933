name: IRS L total failure in the climb
description: IRS-L fails at 120 s (climbing through about 5,000 ft); the IRS L advisory follows its 2 s delay, FCC-L takes its attitude from the other IRSs by SDI and nothing disconnects.
tags: [irs, unit-failure]
flight: {aircraft: b744, route: WSSS/02C WMKK/32L, seed: 1, duration: 180s}
faults:
  - irs_l:total@120s
expect:
  - eicas: {message: IRS L, level: ADVISORY, within: 5s, after: irs_l:total}
  - no_autopilot_disconnect: true
  - not_isolated: [fcc_l, fcc_c, fcc_r]
