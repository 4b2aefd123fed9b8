#pragma once
// The scale sweeps (BM_Sweep/...): the tracker per frame from 10 to 10,000 objects, over 1 to 20
// classes (balanced and skewed), dense and sparse association, on 1 and 2 threads. The variants
// of one sweep point run back to back on one scene, so their ratios see the same machine state.
// Registered at run time because --quick changes the points. Names are key:value segments that
// tools/plot-bench.py reads: BM_Sweep/objects/geometry:spread/n:1000/classes:20/dist:balanced/
// assoc:dense/threads:2.

namespace cort::bench {

struct SweepOptions {
  bool quick = false;        // fewer points and frames: checks the chain in about a minute
  double motion_gate = 0.0;  // > 0: also the sparse variant with stage2.motion_gate at this value
};

void registerSweeps(const SweepOptions& options);

}  // namespace cort::bench
