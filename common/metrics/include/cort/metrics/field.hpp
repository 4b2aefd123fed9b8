#pragma once
// A metric field under its TrackEval name, for writers (JSON, CSV, tables) that list every field
// without knowing each metric's struct.

namespace cort::metrics {

struct NamedValue {
  const char* name;  // TrackEval's field name ("MOTA", "CLR_TP", "HOTA(0)")
  double value;
  bool is_count;     // an integer field (printed without decimals)
};

}  // namespace cort::metrics
