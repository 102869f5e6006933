name: "CFIT: a sink after lift-off (GPWS mode 3)"
description: >
  B744 EGVA 09, lift-off at about 31 s. At 40 s (about 480 ft RA) a common-mode fault
  biases all three FCCs' pitch commands 15 deg nose down for 8 s (no channel disagrees,
  so none is isolated): the climb turns into an altitude loss and the GPWS calls DON'T
  SINK once the loss passes its allowance (5.4 ft + 9.2 % of the RA).
tags: [gpws, cfit, quick]
flight: {aircraft: b744, route: EGVA/09 EGLL/09L, cruise_fl: 60, seed: 1, duration: 60s}
faults:
  - fcc_l:bias@40s:axis=pitch,value=-15,for=8s
  - fcc_c:bias@40s:axis=pitch,value=-15,for=8s
  - fcc_r:bias@40s:axis=pitch,value=-15,for=8s
expect:
  - gpws: {aural: "DON'T SINK", within: 15s, after: fcc_l:bias}
  - not_isolated: [fcc_l, fcc_c, fcc_r]
