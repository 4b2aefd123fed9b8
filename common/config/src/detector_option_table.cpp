// cort-detector's configuration keys. The defaults are those of DetectorNodeOptions and the
// backends' options (services/detector); detector_config_test checks that they agree.

#include "cort/config/service_option_tables.hpp"
#include "option_key_builders.hpp"

namespace cort::config {

namespace {

OptionTable makeTable() {
  using namespace keys;
  OptionTable t;
  t.program = "cort-detector";
  t.title = "cort-detector configuration";
  t.table_source = "common/config/src/detector_option_table.cpp";
  t.sections = {
      {"", "", "", ""},
      {"motion", "background subtraction, the embedded default",
       "OpenCV's MOG2 for a static camera: the foreground mask is opened and closed, and the external contours are "
       "the boxes. A box's class comes from its shape, height / width: `Pedestrian` from `pedestrian_min_aspect`, "
       "`Cyclist` from `cyclist_min_aspect`, `Car` below (classes the configuration lacks are not reported). "
       "Objects are learnt as background while they stand still.",
       ""},
      {"onnx", "a YOLO model through OpenCV dnn",
       "YOLOv8 / YOLO11 outputs `[1, 4+nc, N]` and YOLOv5 outputs `[1, N, 5+nc]`, told apart by shape. The image is "
       "letterboxed to `input_size`, boxes are suppressed per class (NMS) and mapped back. No weights ship with "
       "CORT and none are downloaded.",
       ""},
      {"hog", "OpenCV's built-in HOG people detector", "", ""},
      {"cascade", "a Haar or LBP cascade",
       "For example Debian opencv-data's `/usr/share/opencv4/haarcascades/haarcascade_fullbody.xml`.", ""},
      {"images", "cort/images, for cort-reid", "", ""},
  };
  t.keys = {
      text("classes", "kitti",
           "The tracker configuration (a YAML file or a preset name) whose class table the detections carry. "
           "cort-tracker refuses frames whose table is not its own: name the configuration it runs."),
      choice("backend", {"motion", "onnx", "hog", "cascade"}, "The detection backend: its section below."),

      integer("motion.history", 200, atLeast(1), atMost(100000), "Frames the background model remembers."),
      number("motion.var_threshold", 16.0, atLeast(0.1), atMost(1e6),
             "MOG2's threshold on the squared Mahalanobis distance that makes a pixel foreground."),
      integer("motion.open_size", 3, atLeast(1), atMost(99), "Side of the opening kernel, pixels: removes speckle."),
      integer("motion.close_size", 9, atLeast(1), atMost(99), "Side of the closing kernel, pixels: fills holes."),
      number("motion.min_area", 150.0, atLeast(0), atMost(1e9), "Smallest box reported, pixels."),
      number("motion.max_area_fraction", 0.5, above(0), atMost(1),
             "Largest box reported, as a fraction of the image (a lighting change makes one huge box)."),
      number("motion.pedestrian_min_aspect", 1.6, above(0), atMost(100),
             "Height / width from which a box is a `Pedestrian`."),
      number("motion.cyclist_min_aspect", 1.05, above(0), atMost(100),
             "Height / width from which a box is a `Cyclist` (below `pedestrian_min_aspect`); below it, a `Car`."),

      text("onnx.model", "", "The model file (`.onnx`). Required with `backend: onnx`."),
      text("onnx.class_names", "",
           "The model's class names, one per line, in output order. Required with `backend: onnx`."),
      nameMap("onnx.class_map",
              "Model class → configuration class, e.g. `{person: Pedestrian, car: Car}`; model classes not named are "
              "not reported. Empty: each model class to the configuration class of the same name "
              "(case-insensitive), if any."),
      numbers("onnx.input_size", ConfigType::Integer, {640, 640}, atLeast(8), atMost(8192),
              "The model's input, [width, height]."),
      choice("onnx.layout", {"auto", "v8", "v5"}, "The output layout; `auto` tells them apart by shape."),
      number("onnx.conf_threshold", 0.25, atLeast(0), atMost(1), "Lowest score kept (v5: objectness × class score)."),
      number("onnx.nms_iou", 0.45, atLeast(0.01), atMost(1),
             "IoU above which the lower-scored of two boxes of one class is suppressed."),

      text("hog.class", "Pedestrian", "The configuration class of every detection."),
      number("hog.scale_step", 1.05, above(1), atMost(2), "Image pyramid step."),

      text("cascade.file", "", "The cascade file (`.xml`). Required with `backend: cascade`."),
      text("cascade.class", "Pedestrian", "The configuration class of every detection."),
      number("cascade.scale_step", 1.05, above(1), atMost(2), "Image pyramid step."),
      integer("cascade.min_neighbors", 3, atLeast(0), atMost(100), "Neighbours a detection needs to be kept."),

      boolean("images.publish", false, "Also publish each image on cort/images (before its detections), for cort-reid."),
      choice("images.encoding", {"jpeg", "bgr8"}, "`jpeg`, or raw `bgr8`."),
      choice("images.reliability", {"reliable", "best-effort"},
             "`reliable`: cort-reid sees every frame; `best-effort`: a slow reader loses frames, the detector never waits."),
  };
  return t;
}

}  // namespace

const OptionTable& detectorOptionTable() {
  static const OptionTable table = makeTable();
  return table;
}

}  // namespace cort::config
