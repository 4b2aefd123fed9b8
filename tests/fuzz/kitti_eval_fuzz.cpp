// cort-eval on one KITTI sequence: the gt and tracker label_02 files loaded as TrackEval's
// Kitti2DBox does, preprocessed per class (car, pedestrian) and scored by every metric. The
// input's first byte is the sequence length (the seqmap's), then the gt file, a NUL byte, and
// the tracker's result file.

#include <cstddef>
#include <cstdint>

#include "cort/io/sequence.hpp"
#include "cort/metrics/eval_sequence.hpp"
#include "cort/metrics/kitti_dataset.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static cort::fuzz::InputFile gt_file, tracker_file;
  if (size == 0) return 0;
  const auto parts = cort::fuzz::splitParts(data + 1, size - 1, 2);
  if (parts.size() < 2) return 0;
  cort::metrics::KittiSequenceFiles files;
  files.name = "0000";
  files.num_frames = data[0];
  files.gt_file = gt_file.write(parts[0]);
  files.tracker_file = tracker_file.write(parts[1]);
  try {
    (void)cort::metrics::evaluateKitti({files}, {cort::metrics::KittiClass::Car, cort::metrics::KittiClass::Pedestrian},
                                       /*threads=*/1);
  } catch (const cort::io::ParseError&) {
  } catch (const cort::metrics::EvalError&) {
  }
  return 0;
}
