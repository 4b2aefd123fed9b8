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
  min_score: 0.9
track:
  in_patience: 1
  out_patience: 20
  init_score: 0.95
stage1:
  metric: ciou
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
  reupdate_after_misses: true
  std_position: 0.05
  std_velocity: 0.0125
  std_measurement: 0.05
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
