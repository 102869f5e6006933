name: engine 2 oil leak from the climb
description: >
  Engine 2 loses 2 qt of oil a minute from 400 s: ENG 2 OIL QTY at the 4 qt low level
  about 7 minutes later, then the oil pressure falls to its red line (ENG 2 OIL PRESS);
  the crew cuts the engine off (>ENG 2 SHUTDOWN) and the FCCs fly on with three.
flight: {aircraft: b744, route: WSSS/02C WMKK/32L, seed: 1, duration: 1000s}
faults:
  - eec_2:oil_leak@400s:rate_qt_per_min=2
expect:
  - eicas: {message: ENG 2 OIL QTY, level: ADVISORY, within: 9m, after: eec_2:oil_leak}
  - eicas: {message: ENG 2 OIL PRESS, level: ADVISORY, within: 10m, after: eec_2:oil_leak}
  - eicas: {message: '>ENG 2 SHUTDOWN', level: CAUTION, within: 10m, after: eec_2:oil_leak}
  - no_eicas: {level: [WARNING]}
  - no_autopilot_disconnect: true
