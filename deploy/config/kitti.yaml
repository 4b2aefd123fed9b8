# KITTI tracking (10 frames/s, 1242x375). The class list is KITTI's own, so label_02 files and
# PointRCNN detections read without renaming. See README.md for every key.
classes: [Car, Van, Truck, Pedestrian, Person, Cyclist, Tram, Misc]
groups: per-class
mode: cort
threads: 0
parallel_min_pairs: 300
detection:
  # PointRCNN scores are logistic(logit): 0.5 keeps the detections the detector itself calls
  # more likely than not. Issue 3 tunes this preset with cort-eval.
  min_score: 0.5
track:
  in_patience: 2
  # 10 frames/s: one second of dead reckoning bridges most occlusions behind parked cars.
  out_patience: 10
  init_score: 0.0
stage1:
  metric: ciou
  # 10 frames/s moves boxes further between frames than 30 frames/s: a looser gate.
  max_cost: 0.9
stage2:
  enabled: true
  history: 10
  max_cost: 0.3
recovery:
  enabled: false
  min_score: 0.1
  max_cost: 0.5
motion:
  reupdate_after_misses: false
  std_position: 0.05
  std_velocity: 0.00625
  std_measurement: 0.05
assignment:
  solver: jonker-volgenant
  dummy_margin: 1.0
output:
  box: filtered
  tentative: false
  dead_reckoned: false
offline:
  backfill_tentative: false
  max_interpolation_gap: 0
