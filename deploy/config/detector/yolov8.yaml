# yaml-language-server: $schema=../cort-detector.schema.json
# A YOLOv8 / YOLO11 model trained on COCO, exported to ONNX by you (no weights ship with CORT),
# its COCO classes mapped to KITTI's. cort-detector -c deploy/config/detector/yolov8.yaml SOURCE
classes: kitti
backend: onnx
onnx:
  model: models/yolov8n.onnx        # relative to the working directory
  class_names: models/coco.names    # one name per line, in the model's output order
  class_map: {person: Pedestrian, bicycle: Cyclist, car: Car}
  input_size: [640, 640]
  layout: v8                        # [1, 4+nc, N]
  conf_threshold: 0.25
  nms_iou: 0.45
images:
  publish: true
