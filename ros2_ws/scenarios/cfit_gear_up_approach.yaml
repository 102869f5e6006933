name: "CFIT: a gear-up approach as the GPWS sees it (mode 4A)"
description: >
  B744 to EGLL 09L. At 800 s (about 1,000 ft RA on the glideslope) the LGCIU's bus goes
  silent: the GPWS has no gear-down-and-locked discrete and takes the gear as up, as the
  real computer does. Below 500 ft RA under 190 kt it calls TOO LOW GEAR (at about 836 s).
  The crew model always lowers the gear, so a forgotten gear lever is not modelled.
tags: [gpws, cfit]
flight: {aircraft: b744, route: EGVA/09 EGLL/09L, cruise_fl: 60, seed: 1, duration: 850s}
faults:
  - lgciu_1:silent@800s
expect:
  - gpws: {aural: TOO LOW GEAR, within: 40s, after: lgciu_1:silent}
