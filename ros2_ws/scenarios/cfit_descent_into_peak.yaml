name: "CFIT: a descent into rising terrain (GPWS look-ahead)"
description: >
  B744 EGVA 09 to EGLL 09L at FL060. A 1,350 m peak (radius 5 km, on 190 m of ground)
  stands under the descent 7.8 minutes after take-off, where the aircraft passes at about
  5,360 ft: some 300 ft above its top. From about 420 s the descent projected 50 s ahead
  no longer clears it by 100 ft: the look-ahead calls CAUTION TERRAIN. (A 1,050 m peak,
  passed 1,300 ft above, raised nothing in the recording of that flight: neither the
  look-ahead nor mode 2, whose closure rate is filtered over some 20 s.) The plant, the
  radio altimeters and the GPWS's database all have the peak.
tags: [gpws, cfit, terrain]
flight:
  aircraft: b744
  route: EGVA/09 EGLL/09L
  cruise_fl: 60
  seed: 1
  duration: 480s
  terrain: {peak: {lat_deg: 51.538, lon_deg: -1.081, height_m: 1350, radius_m: 5000}}
expect:
  - gpws: {aural: CAUTION TERRAIN, within: 40s, after: 400s}
