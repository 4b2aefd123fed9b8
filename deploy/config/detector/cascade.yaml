# yaml-language-server: $schema=../cort-detector.schema.json
# People from Debian opencv-data's full-body Haar cascade (apt-get install opencv-data).
classes: kitti
backend: cascade
cascade:
  file: /usr/share/opencv4/haarcascades/haarcascade_fullbody.xml
  class: Pedestrian
  scale_step: 1.05
  min_neighbors: 3
