name: the short route, nominal
description: B744 EGVA 09 to EGLL 09L at FL060 (about 15 minutes), the shortest flight with an approach; no warning or caution, no GPWS alert (the callouts excepted), an autoland in the touchdown zone.
tags: [nominal]
flight: {aircraft: b744, route: EGVA/09 EGLL/09L, cruise_fl: 60, seed: 1}
expect:
  - no_eicas: [WARNING, CAUTION]
  - no_gpws: true
  - no_autopilot_disconnect: true
  - touchdown: {runway: EGLL 09L, past_threshold_m: [300, 600], centreline_m: 3, sink_ft_s: 3}
  - completed: true
