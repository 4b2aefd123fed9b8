# yaml-language-server: $schema=cort-config.schema.json
# MOTChallenge (pedestrians, 7-30 frames/s). MOT det files carry no class: every detection is
# the one class below. See README.md for every key.
# Tuned with cort-eval on the five MOT15 training sequences that have public detections, one
# configuration for all of them. docs/results.md has the search and the scores.
classes: [pedestrian]
groups: per-class
mode: cort
threads: 0
parallel_min_pairs: 300
detection:
  min_score: 0.87
track:
  in_patience: 1
  out_patience: 10
  init_score: 0.96
  # A detection at 0.97 or more is reported from its first frame.
  confirm_score: 0.97
stage1:
  metric: ciou
  # Above 1: boxes that do not overlap can still match (CIoU > -0.065), for the walkers of the
  # 7-14 frames/s sequences.
  max_cost: 1.065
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
  std_position: 0.05
  std_velocity: 0.0115
  std_measurement: 0.053
assignment:
  algorithm: jonker-volgenant
  dummy_margin: 1.0
output:
  box: filtered
  tentative: false
  dead_reckoned: false
offline:
  backfill_tentative: true
  max_interpolation_gap: 5
  min_track_hits: 0
limits:
  max_detections: 4096
  max_cost_cells: 4194304
