# yaml-language-server: $schema=cort-config.schema.json
# The demo input (deploy/samples/synthetic, made by cort-synth): three KITTI-like classes with
# appearance embeddings, so both cascade stages run. Otherwise the defaults.
classes: [Car, Pedestrian, Cyclist]
groups: per-class
mode: cort
threads: 0
parallel_min_pairs: 300
detection:
  min_score: 0.0
track:
  in_patience: 2
  out_patience: 30
  init_score: 0.0
stage1:
  metric: ciou
  max_cost: 0.7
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
  algorithm: jonker-volgenant
  dummy_margin: 1.0
output:
  box: filtered
  tentative: false
  dead_reckoned: false
offline:
  backfill_tentative: false
  max_interpolation_gap: 0
  min_track_hits: 0
limits:
  max_detections: 4096
  max_cost_cells: 4194304
