// cort-reid's configuration keys. The defaults are those of the embedders' options
// (services/reid); reid_config_test checks that they agree.

#include "cort/config/service_option_tables.hpp"
#include "option_key_builders.hpp"

namespace cort::config {

namespace {

OptionTable makeTable() {
  using namespace keys;
  OptionTable t;
  t.program = "cort-reid";
  t.title = "cort-reid configuration";
  t.table_source = "common/config/src/reid_option_table.cpp";
  t.sections = {
      {"", "", "", ""},
      {"hsv", "hsv-stripes, the embedded default: no weights",
       "The crop in `stripes` horizontal stripes, each a hue histogram of its coloured pixels, a bin for its grey "
       "ones (saturation below `min_saturation` or value below `min_value`) and a value histogram, L2-normalised: "
       "stripes × (hue_bins + 1 + value_bins) dimensions.",
       ""},
      {"onnx", "an NCHW re-ID network, OSNet-style, through OpenCV dnn",
       "Each crop is resized to `input_size`, scaled to [0, 1], put in the model's channel order, normalised per "
       "channel as (x − mean) / std, and run in batches of `batch`. The output, `[N, D]` or `[N, D, 1, 1]`, is "
       "L2-normalised by cort-reid (OpenCV 4.6 has no LpNormalization). The model is run once on blank crops at "
       "start-up: another output shape, D = 0 or an input size the model does not take is an error naming the "
       "file. A model whose batch dimension is fixed at 1 is run crop by crop.",
       ""},
      {"images", "", "", ""},
      {"limits", "embeddings per frame", "", ""},
  };
  t.keys = {
      choice("backend", {"hsv-stripes", "onnx"}, "The embedding backend: its section below."),
      choice("mode", {"eager", "lazy"},
             "`eager`: every detection of every frame is embedded; `lazy` (re-ID only when needed, as in the paper): "
             "only the detections cort-tracker asks for on cort/embedding_requests (its `reid.mode: lazy`), "
             "docs/dds-interface.md \"Lazy re-ID\"."),

      integer("hsv.stripes", 6, atLeast(1), atMost(64), "Horizontal stripes."),
      integer("hsv.hue_bins", 8, atLeast(1), atMost(64), "Hue bins per stripe."),
      integer("hsv.value_bins", 4, atLeast(1), atMost(64), "Value bins per stripe."),
      integer("hsv.min_saturation", 48, atLeast(0), atMost(255), "Below it a pixel is grey, not coloured."),
      integer("hsv.min_value", 48, atLeast(0), atMost(255), "Below it a pixel is grey (dark), not coloured."),

      text("onnx.model", "", "The model file (`.onnx`). Required with `backend: onnx`."),
      numbers("onnx.input_size", ConfigType::Integer, {128, 256}, atLeast(8), atMost(4096),
              "The model's input, [width, height]; OSNet's is [128, 256]."),
      numbers("onnx.mean", ConfigType::Number, {0.485, 0.456, 0.406}, kNone, kNone,
              "Per channel, in the model's order, on pixels scaled to [0, 1]: ImageNet's by default, as torchreid's "
              "models are trained."),
      numbers("onnx.std", ConfigType::Number, {0.229, 0.224, 0.225}, above(0), kNone,
              "Per channel, in the model's order, on pixels scaled to [0, 1]."),
      boolean("onnx.rgb", true, "The model takes RGB; `false`: BGR, OpenCV's order."),
      integer("onnx.batch", 16, atLeast(1), atMost(1024), "Crops per forward pass, at most."),

      choice("images.reliability", {"reliable", "best-effort"}, "The cort/images reader's reliability."),

      counts("limits.max_per_class", atLeast(0), kNone,
             "Class → the most embeddings of that class per frame, e.g. `{Pedestrian: 20}`: its highest-scored "
             "detections are embedded and the others are not, so the tracker matches those on geometry alone. "
             "Classes not named are not limited; names are those of the frame's class table. In lazy mode the "
             "limit applies to the detections asked for. The frame's EmbeddingFrame lists its rows "
             "(detection_index); those left out are counted (`limited`)."),
  };
  return t;
}

}  // namespace

const OptionTable& reidOptionTable() {
  static const OptionTable table = makeTable();
  return table;
}

}  // namespace cort::config
