name: IRS C loses its alignment in the climb
description: IRS-C drops from NAV to ATT at 120 s; the IRS C ATT MODE advisory shows, the flight goes on with the other two.
tags: [irs, unit-failure]
flight: {aircraft: b744, route: WSSS/02C WMKK/32L, seed: 1, duration: 180s}
faults:
  - irs_c:alignment_loss@120s
expect:
  - eicas: {message: IRS C ATT MODE, level: ADVISORY, within: 5s, after: irs_c:alignment_loss}
  - no_autopilot_disconnect: true
