# yaml-language-server: $schema=../cort-reid.schema.json
# An OSNet re-ID model exported to ONNX by you (e.g. torchreid's osnet_x0_25; no weights ship
# with CORT). torchreid's models take RGB 128 x 256 crops with ImageNet's mean and std.
backend: onnx
onnx:
  model: models/osnet_x0_25.onnx    # relative to the working directory
  input_size: [128, 256]
  mean: [0.485, 0.456, 0.406]
  std: [0.229, 0.224, 0.225]
  rgb: true
  batch: 16                         # a model exported with batch 1 is run crop by crop
