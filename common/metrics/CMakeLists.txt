# cort_metrics: TrackEval's HOTA, CLEAR MOT and Identity metrics, and its KITTI 2D box and
# MOTChallenge 2D box preprocessing. The metrics use Eigen, the standard library and the core's
# exact assignment solver only; the dataset loaders read files through cort_io.
add_library(cort_metrics
  src/numpy_sum.cpp
  src/eval_sequence.cpp
  src/box_similarity.cpp
  src/hota.cpp
  src/clear.cpp
  src/identity.cpp
  src/count.cpp
  src/evaluation.cpp
  src/row_lines.cpp
  src/kitti_dataset.cpp
  src/mot_dataset.cpp
)
target_include_directories(cort_metrics PUBLIC include)
target_link_libraries(cort_metrics PUBLIC cort_core cort_io Eigen3::Eigen)
