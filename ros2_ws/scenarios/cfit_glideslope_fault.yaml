name: "CFIT: pulled below the glideslope (GPWS mode 5)"
description: >
  B744 to EGLL 09L on the glideslope. At 780 s (about 1,200 ft RA) a common-mode fault
  biases all three FCCs' pitch commands 4 deg nose down: the glideslope law cannot hold
  the beam and the aircraft sinks below it; the GPWS calls GLIDESLOPE past 1.3 dots
  (0.8 s confirmation), 7 s after the fault in this flight.
tags: [gpws, cfit]
flight: {aircraft: b744, route: EGVA/09 EGLL/09L, cruise_fl: 60, seed: 1, duration: 860s}
faults:
  - fcc_l:bias@780s:axis=pitch,value=-4
  - fcc_c:bias@780s:axis=pitch,value=-4
  - fcc_r:bias@780s:axis=pitch,value=-4
expect:
  - gpws: {aural: GLIDESLOPE, within: 10s, after: fcc_l:bias}
  - not_isolated: [fcc_l, fcc_c, fcc_r]
