name: "CFIT: a gear-up approach as the GPWS sees it (TOO LOW GEAR)"
description: >
  B744 to EGLL 09L. At 800 s (about 1,000 ft RA on the glideslope) the LGCIU's bus goes
  silent: the GPWS has no gear-down-and-locked discrete and takes the gear as up, as the
  real computer does. With the landing flaps set that is the reference's mode 4B case
  "gear up, flaps in landing position": TOO LOW GEAR below 245 ft RA under 159 kt
  (mode 4A's 500 ft applies with the flaps up too). The GPWS's radio altitude passes
  245 ft at about 856.5 s; the alert has no confirmation time beyond the 100 ms step
  (in this flight TOO LOW GEAR sounds in the 857th second).
  The crew model always lowers the gear, so a forgotten gear lever is not modelled.
tags: [gpws, cfit]
flight: {aircraft: b744, route: EGVA/09 EGLL/09L, cruise_fl: 60, seed: 1, duration: 862s}
faults:
  - lgciu_1:silent@800s
expect:
  - gpws: {aural: TOO LOW GEAR, within: 1s, after: 856s}
