#pragma once
// OpenCvObjectDetector: cort-detector's `hog` and `cascade` backends, OpenCV's classic
// detectors, each reporting one configuration class.
//   hog:     the HOG + linear SVM people detector built into OpenCV (no file needed);
//   cascade: a Haar or LBP cascade file (e.g. Debian opencv-data's
//            /usr/share/opencv4/haarcascades/haarcascade_fullbody.xml).
// Scores: hog's SVM margin mapped by a logistic to (0, 1); cascade's detections all 1.

#include <string>
#include <vector>

#include <opencv2/objdetect.hpp>

#include "cort/detector/detector_backend.hpp"
#include "cort/tracker/class_names.hpp"

namespace cort::detector {

struct OpenCvObjectOptions {
  enum class Kind { Hog, Cascade } kind = Kind::Hog;
  std::string cascade;               // the cascade file (Kind::Cascade)
  std::string class_name = "Pedestrian";  // the configuration class every detection gets
  double scale_step = 1.05;          // image pyramid step (> 1)
  int min_neighbors = 3;             // cascade: neighbours a detection needs
};

class OpenCvObjectDetector : public DetectorBackend {
 public:
  // Throws std::invalid_argument for a class not in `classes` or a bad option, and
  // std::runtime_error naming the cascade file when it cannot be loaded.
  OpenCvObjectDetector(OpenCvObjectOptions options, const ClassNames& classes);
  std::vector<Detection> detect(const cv::Mat& image) override;

 private:
  OpenCvObjectOptions options_;
  ClassId class_id_ = 0;
  cv::HOGDescriptor hog_;
  cv::CascadeClassifier cascade_;
};

}  // namespace cort::detector
