# yaml-language-server: $schema=cort-config.schema.json
# KITTI tracking (10 frames/s, 1242x375). The class list is KITTI's own, so label_02 files and
# PointRCNN detections read without renaming. See README.md for every key.
# Tuned with cort-eval on the KITTI dev split with the public PointRCNN detections: one
# configuration for every sequence and class. docs/results.md has the search and the scores.
classes: [Car, Van, Truck, Pedestrian, Person, Cyclist, Tram, Misc]
groups:
  # Pedestrian boxes projected from PointRCNN's 3D boxes are loose and jitter (their width is
  # the cuboid's footprint, which turns with the heading), so the filter trusts them less. Stage
  # 1 takes them from 0.85; cars get their low-score boxes through recovery, which gives
  # pedestrians as much clutter as it recovers. docs/results.md has the held-out figures.
  Pedestrian:
    detection: {min_score: 0.85}
    recovery: {enabled: false}
    motion: {std_measurement: 0.055}
mode: cort
threads: 0
parallel_min_pairs: 300
detection:
  # PointRCNN scores are logistic(logit): 0.89 is a logit of 2.1. Below it the detector's
  # boxes are mostly clutter on KITTI; recovery and the offline backfill take back the recall.
  min_score: 0.89
track:
  in_patience: 1
  # 10 frames/s: 2.5 s of dead reckoning bridges most occlusions behind parked cars.
  out_patience: 25
  init_score: 0.93
  # A car detected at 0.99 or more is reported from its first frame.
  confirm_score: 0.99
stage1:
  metric: ciou
  # 10 frames/s moves boxes further between frames than 30 frames/s: a looser gate
  # (CIoU > 0.14) than the default.
  max_cost: 0.86
stage2:
  enabled: true
  history: 10
  max_cost: 0.3
recovery:
  # Partly occluded cars score low: their tracks take detections down to 0.55.
  enabled: true
  min_score: 0.55
  max_cost: 0.44
  tentative: true
motion:
  reupdate_after_misses: true
  # The ego vehicle turns: new tracks start moving with the scene.
  birth_velocity: true
  std_position: 0.02
  std_velocity: 0.023
  std_measurement: 0.028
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
