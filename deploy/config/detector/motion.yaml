# yaml-language-server: $schema=../cort-detector.schema.json
# cort-detector's embedded default, background subtraction for a static camera, publishing each
# image for cort-reid. Needs no files. cort-detector -c deploy/config/detector/motion.yaml SOURCE
classes: kitti                # the tracker's configuration: its class table labels the detections
backend: motion
motion:
  history: 200
  var_threshold: 16.0
  min_area: 150.0
  pedestrian_min_aspect: 1.6  # height / width from which a box is a Pedestrian
  cyclist_min_aspect: 1.05    # ... a Cyclist; below, a Car
images:
  publish: true
  encoding: jpeg
  reliability: reliable
