name: two FCC failures disconnect the autopilot
description: FCC-C is isolated after a pitch hard-over at 120 s; FCC-L's bias in roll at 150 s leaves two channels that disagree, the autopilot disconnects with the warning and the crew flies on by hand.
tags: [fcc, unit-failure]
flight: {aircraft: b744, route: WSSS/02C WMKK/32L, seed: 1, duration: 200s}
faults:
  - fcc_c:hardover@120s:axis=pitch
  - fcc_l:bias@150s:axis=roll,value=10
expect:
  - isolated: {unit: fcc_c, within: 1s, after: fcc_c:hardover}
  - autopilot_disconnect: {within: 10s, after: fcc_l:bias}
  - eicas: {message: ">AUTOPILOT DISC", level: WARNING, within: 10s, after: fcc_l:bias}
  - flown_by_crew: true
