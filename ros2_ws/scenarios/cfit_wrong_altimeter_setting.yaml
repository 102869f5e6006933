name: "CFIT: a wrong altimeter setting on the approach (GPWS mode 2)"
description: >
  B744 EGVA 09 to EGLL 09L at FL060 on a low-pressure day (QNH 980 hPa) with the ADCs
  left at 1013.25: every baro-corrected altitude, the one the FCCs fly, reads about
  920 ft high, so the aircraft holds the approach altitude about 920 ft low. A ridge of
  420 m (half-width 3 km) lies across the track where it levels off (about 640 s): it
  passes some 500 ft over the crest instead of 1,400 ft. The look-ahead, fed the same
  wrong baro altitude, is fooled, as a barometric EGPWS is; the radio altitude is not:
  the closure rate over the ridge's flank sounds TERRAIN TERRAIN (mode 2A).
tags: [gpws, cfit, terrain]
flight:
  aircraft: b744
  route: EGVA/09 EGLL/09L
  cruise_fl: 60
  seed: 1
  duration: 700s
  qnh: 980
  altimeter_setting: 1013.25
  terrain: {ridge: {lat1_deg: 51.44, lon1_deg: -0.7762, lat2_deg: 51.51, lon2_deg: -0.7762, height_m: 420, half_width_m: 3000}}
expect:
  - gpws: {aural: TERRAIN TERRAIN, within: 120s, after: 580s}
