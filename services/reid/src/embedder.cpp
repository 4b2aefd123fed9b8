#include "cort/reid/embedder.hpp"

#include <algorithm>
#include <cmath>

namespace cort::reid {

cv::Rect pixelRect(const Box& box, cv::Size size) {
  const int x1 = std::clamp(static_cast<int>(std::floor(box.x1)), 0, size.width);
  const int y1 = std::clamp(static_cast<int>(std::floor(box.y1)), 0, size.height);
  const int x2 = std::clamp(static_cast<int>(std::ceil(box.x2)), 0, size.width);
  const int y2 = std::clamp(static_cast<int>(std::ceil(box.y2)), 0, size.height);
  if (x2 <= x1 || y2 <= y1) return {};
  return {x1, y1, x2 - x1, y2 - y1};
}

void normalizeRows(cv::Mat& rows) {
  CV_Assert(rows.type() == CV_32F && rows.dims == 2);
  const float uniform = rows.cols > 0 ? 1.0f / std::sqrt(static_cast<float>(rows.cols)) : 0.0f;
  for (int r = 0; r < rows.rows; ++r) {
    float* row = rows.ptr<float>(r);
    double norm2 = 0.0;
    for (int k = 0; k < rows.cols; ++k) norm2 += static_cast<double>(row[k]) * row[k];
    if (norm2 > 0 && std::isfinite(norm2)) {
      const double inv = 1.0 / std::sqrt(norm2);
      for (int k = 0; k < rows.cols; ++k) row[k] = static_cast<float>(row[k] * inv);
    } else {
      std::fill(row, row + rows.cols, uniform);
    }
  }
}

}  // namespace cort::reid
