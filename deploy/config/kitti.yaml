# yaml-language-server: $schema=cort-config.schema.json
# KITTI tracking (10 frames/s, 1242x375). The class list is KITTI's own, so label_02 files and
# PointRCNN detections read without renaming. See README.md for every key.
# Tuned with cort-eval on the KITTI dev split with the public PointRCNN detections: one
# configuration for every sequence and class. docs/results.md has the search and the scores.
classes: [Car, Van, Truck, Pedestrian, Person, Cyclist, Tram, Misc]
groups: per-class
mode: cort
threads: 0
parallel_min_pairs: 300
detection:
  # PointRCNN scores are logistic(logit): 0.9 is a logit of 2.2. Below it the detector's
  # boxes are mostly clutter on KITTI; the offline backfill recovers the recall.
  min_score: 0.9
track:
  in_patience: 2
  # 10 frames/s: 1.5 s of dead reckoning bridges most occlusions behind parked cars.
  out_patience: 15
  init_score: 0.9
stage1:
  metric: ciou
  # 10 frames/s moves boxes further between frames than 30 frames/s: a looser gate
  # (CIoU > 0.2) than the default.
  max_cost: 0.8
stage2:
  enabled: true
  history: 10
  max_cost: 0.3
recovery:
  enabled: false
  min_score: 0.1
  max_cost: 0.5
motion:
  reupdate_after_misses: true
  std_position: 0.015
  std_velocity: 0.025
  std_measurement: 0.025
assignment:
  algorithm: jonker-volgenant
  dummy_margin: 1.0
output:
  box: filtered
  tentative: false
  dead_reckoned: false
offline:
  backfill_tentative: true
  max_interpolation_gap: 15
  min_track_hits: 8
limits:
  max_detections: 4096
  max_cost_cells: 4194304
