// cort-eval on one MOTChallenge sequence: the gt and tracker files loaded as TrackEval's
// MotChallenge2DBox does, preprocessed and scored by every metric. The input's first byte is the
// sequence length (seqinfo.ini's seqLength), its second the options (bit 0: no preprocessing,
// bits 1-3: the benchmark, auto, MOT15, MOT16, MOT17, MOT20), then the gt file, a NUL byte, and
// the tracker's result file.

#include <cstddef>
#include <cstdint>

#include "cort/io/sequence.hpp"
#include "cort/metrics/eval_sequence.hpp"
#include "cort/metrics/mot_dataset.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static cort::fuzz::InputFile gt_file, tracker_file;
  if (size < 2) return 0;
  const auto parts = cort::fuzz::splitParts(data + 2, size - 2, 2);
  if (parts.size() < 2) return 0;
  cort::metrics::MotSequenceFiles files;
  files.name = "MOT-00";
  files.num_frames = data[0];
  files.gt_file = gt_file.write(parts[0]);
  files.tracker_file = tracker_file.write(parts[1]);
  cort::metrics::MotOptions options;
  options.do_preproc = (data[1] & 1) == 0;
  constexpr cort::metrics::MotBenchmark kBenchmarks[] = {
      cort::metrics::MotBenchmark::Auto, cort::metrics::MotBenchmark::MOT15, cort::metrics::MotBenchmark::MOT16,
      cort::metrics::MotBenchmark::MOT17, cort::metrics::MotBenchmark::MOT20};
  options.benchmark = kBenchmarks[((data[1] >> 1) & 7) % 5];
  try {
    (void)cort::metrics::evaluateMot({files}, options, /*threads=*/1);
  } catch (const cort::io::ParseError&) {
  } catch (const cort::metrics::EvalError&) {
  }
  return 0;
}
