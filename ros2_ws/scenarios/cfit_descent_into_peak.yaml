name: "CFIT: a descent into rising terrain (GPWS mode 2 and look-ahead)"
description: >
  B744 EGVA 09 to EGLL 09L at FL060. A 1,050 m peak (radius 5 km) stands under the
  descent about 7.5 minutes after take-off, where the aircraft passes at about 5,400 ft:
  about 1,200 ft above its top. The look-ahead calls CAUTION TERRAIN ahead of it, the
  closure rate over its flank TERRAIN TERRAIN (mode 2A). The plant, the radio altimeters
  and the GPWS's database all have the peak.
tags: [gpws, cfit, terrain]
flight:
  aircraft: b744
  route: EGVA/09 EGLL/09L
  cruise_fl: 60
  seed: 1
  duration: 520s
  terrain: {peak: {lat_deg: 51.538, lon_deg: -1.081, height_m: 1050, radius_m: 5000}}
expect:
  - gpws: {aural: CAUTION TERRAIN, within: 120s, after: 380s}
  - gpws: {aural: TERRAIN TERRAIN, within: 120s, after: 380s}
