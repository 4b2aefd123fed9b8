#pragma once
// MotionDetector: cort-detector's `motion` backend, for static cameras. It needs no model file,
// so it is the embedded default.
//
// Each frame goes through OpenCV's MOG2 background subtractor; the foreground mask is opened
// (removes speckle), closed (fills the holes of textured objects) and split into external
// contours. A contour's bounding box is a detection when its area is at least `min_area` and at
// most `max_area_fraction` of the image. Its class comes from the first shape rule whose aspect
// range (box height / width) holds it. Its score is 0.5 + 0.5 x the fraction of the box the
// contour fills, so solid blobs score high and thin artefacts low.
//
// Objects present from the first frame are learnt as background until they move. Two objects
// that touch are one contour.

#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/video/background_segm.hpp>

#include "cort/detector/detector_backend.hpp"
#include "cort/tracker/class_names.hpp"
#include "cort/tracker/detection.hpp"

namespace cort::detector {

// Boxes with min_aspect <= height / width < max_aspect get class `class_name`.
struct ShapeRule {
  std::string class_name;
  double min_aspect = 0.0;
  double max_aspect = 1e9;
};

struct MotionDetectorOptions {
  int history = 200;            // MOG2: frames the background model remembers
  double var_threshold = 16.0;  // MOG2: squared Mahalanobis distance that makes a pixel foreground
  int open_size = 3;            // morphology kernel sides, pixels (odd, >= 1)
  int close_size = 9;
  double min_area = 150.0;      // smallest detection, pixels
  double max_area_fraction = 0.5;
  // KITTI-like shapes: people are tall, cyclists in between, vehicles wide.
  std::vector<ShapeRule> rules = {{"Pedestrian", 1.6, 1e9}, {"Cyclist", 1.05, 1.6}, {"Car", 0.0, 1.05}};
};

class MotionDetector : public DetectorBackend {
 public:
  // Throws std::invalid_argument naming the option: a rule whose class is not in `classes`, an
  // empty rule list, even or non-positive kernel sizes, a non-positive history or threshold,
  // a negative area, a max_area_fraction outside (0, 1].
  MotionDetector(MotionDetectorOptions options, const ClassNames& classes);

  // One frame (8-bit, 1 or 3 channels, the same size every time: std::invalid_argument
  // otherwise). Detections in contour order, class ids of `classes`.
  std::vector<Detection> detect(const cv::Mat& image) override;

 private:
  MotionDetectorOptions options_;
  std::vector<ClassId> rule_classes_;
  cv::Ptr<cv::BackgroundSubtractorMOG2> subtractor_;
  cv::Mat open_kernel_, close_kernel_;
  cv::Size size_;
};

}  // namespace cort::detector
