#pragma once
// SceneRenderer: draws a synthetic scene's ground truth as camera frames (OpenCV, BGR 8-bit), so
// detectors and re-ID can run on pixels whose truth is known.
//
// Every object is its class's outline (ObjectShape: a vehicle body with cabin and wheels, a
// person with head, torso and legs, a cyclist on two wheels) filled with a texture of its own:
// two colours and a stripe or check pattern drawn from (seed, id), so appearance tells
// identities apart. The background is a static sky and a noisy textured ground; every frame adds
// a little sensor noise. Objects are drawn far to near (a lower box bottom is nearer the camera,
// as on a ground plane), so nearer objects occlude farther ones, and what is left of each
// object's outline is measured: its visible fraction, for the ground truth.
//
// Deterministic: the same seed and rows give the same pixels (OpenCV's drawing and cv::RNG are
// exact), whatever the platform.

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "cort/io/sequence.hpp"
#include "cort/tracker/class_names.hpp"

namespace cort::synth {

// The frame sizes a renderer draws, per side in pixels.
inline constexpr int kMinRenderSide = 16;
inline constexpr int kMaxRenderSide = 8192;

struct RenderOptions {
  std::uint32_t seed = 1;
  double sensor_noise = 2.0;  // std of the per-pixel noise added to each frame, in grey levels
};

struct RenderedFrame {
  cv::Mat image;  // CV_8UC3, BGR
  // Per row given, in order: the fraction of its outline's pixels inside the image that no
  // nearer object covers (0..1; 0 when its outline has no pixel in the image).
  std::vector<double> visible;
};

class SceneRenderer {
 public:
  // Throws std::invalid_argument for a size outside [kMinRenderSide, kMaxRenderSide] or a
  // negative or non-finite sensor noise.
  SceneRenderer(int width, int height, const ClassNames& classes, RenderOptions options = {});

  // One frame: `rows` are the frame's ground truth (boxes in image coordinates; `type` a class
  // of `classes`, else drawn as Generic). Throws std::invalid_argument for a non-finite box.
  RenderedFrame render(std::int64_t frame, const std::vector<io::TrackedBox>& rows) const;

  int width() const { return width_; }
  int height() const { return height_; }

 private:
  int width_, height_;
  ClassNames classes_;
  RenderOptions options_;
  cv::Mat background_;
};

// The rendered occlusion written into ground-truth rows: visibility (the visible fraction of the
// unclipped box, as generated) times `visible[i]`, and KITTI's occluded level from `visible[i]`:
// 0 at 0.95 or more, 1 at 0.5 or more, else 2. Throws std::invalid_argument on a size mismatch.
void applyRenderedVisibility(std::vector<io::TrackedBox>& rows, const std::vector<double>& visible);

}  // namespace cort::synth
