name: fuel exhaustion in the climb
description: >
  The demo with 2,500 kg of fuel for a 5.4 t trip (flown with allow_fuel_shortage): the
  feeds run dry in the climb (about 5.5 min), every engine flames out, EICAS shows
  ENG n FAIL and FUEL QTY LOW; the flight does not complete.
flight: {aircraft: b744, route: WSSS/02C WMKK/32L, seed: 1, fuel_kg: 2500, allow_fuel_shortage: true, duration: 420s}
expect:
  - eicas: {message: ENG 1 FAIL, level: CAUTION}
  - eicas: {message: ENG 4 FAIL, level: CAUTION}
  - eicas: {message: FUEL QTY LOW, level: CAUTION}
  - completed: false
