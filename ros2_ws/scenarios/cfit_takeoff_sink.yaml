name: "CFIT: a sink after lift-off (GPWS mode 3)"
description: >
  B744 EGVA 09, lift-off at about 31 s. At 40 s (about 480 ft RA) a common-mode fault
  biases all three FCCs' pitch commands 15 deg nose down for 8 s (no channel disagrees,
  so none is isolated): the climb tops at about 970 ft (720 ft RA) at 46 s and turns into
  an altitude loss; the loss passes mode 3's allowance (5.4 ft + 9.2 % of the RA: 70 ft)
  at about 49.3 s and DON'T SINK follows at once (mode 3 confirms nothing beyond the
  computer's 100 ms step). The look-ahead's CAUTION TERRAIN and mode 1's SINK RATE sound
  too (the recording of this flight has them at 47.2 s and 49.6 s).
tags: [gpws, cfit, quick]
flight: {aircraft: b744, route: EGVA/09 EGLL/09L, cruise_fl: 60, seed: 1, duration: 52s}
faults:
  - fcc_l:bias@40s:axis=pitch,value=-15,for=8s
  - fcc_c:bias@40s:axis=pitch,value=-15,for=8s
  - fcc_r:bias@40s:axis=pitch,value=-15,for=8s
expect:
  - gpws: {aural: "DON'T SINK", within: 1s, after: 49s}
  - gpws: {aural: SINK RATE, within: 12s, after: fcc_l:bias}
  - not_isolated: [fcc_l, fcc_c, fcc_r]
