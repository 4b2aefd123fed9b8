#include "cort/dds/convert.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "cort/dds/group_state.hpp"
#include "cort/dds/message_keys.hpp"
#include "cort/dds/qos.hpp"
#include "cort/geometry/box_check.hpp"
#include "message_fields.hpp"

namespace cort::dds {

namespace {

// "cort/detections frame 12: " — the prefix of every validation error.
std::string where(const char* topic_name, std::int64_t frame) {
  return std::string(topic_name) + " frame " + std::to_string(frame) + ": ";
}

// nullptr when finite, else " is NaN" / " is infinite" (the tail of an error message).
const char* nonFinite(double value) {
  if (std::isnan(value)) return " is NaN";
  if (std::isinf(value)) return " is infinite";
  return nullptr;
}

// The core's box rule (box_check.hpp), so a box is refused here exactly as Tracker::step would
// refuse it, but with the topic, frame and field. Detections get the whole rule; tracks are the
// tracker's own predictions, which may leave the coordinate bound: they must only be finite.
void checkBox(const msg::BoundingBox& box, const std::string& prefix, const char* array, std::size_t i,
              double max_coordinate) {
  if (const auto problem = findBoxProblem(Box{box.x1(), box.y1(), box.x2(), box.y2()}, max_coordinate))
    throw std::invalid_argument(prefix + problem->describe(element(array, i) + ".box"));
}

void checkDetectionBox(const msg::BoundingBox& box, const std::string& prefix, std::size_t i) {
  checkBox(box, prefix, "detections", i, kMaxBoxCoordinate);
}

void checkTrackBox(const msg::BoundingBox& box, const std::string& prefix, std::size_t i) {
  checkBox(box, prefix, "tracks", i, std::numeric_limits<double>::max());
}

// The key of every stream-scoped message.
template <class Key>
void checkStream(const std::string& prefix, const Key& stream) {
  const std::string problem = streamNameProblem(std::string_view(stream.c_str(), stream.size()));
  if (!problem.empty()) throw std::invalid_argument(prefix + "stream " + problem);
}

void checkName(const std::string& prefix, const std::string& field, const std::string& name) {
  const std::string problem = nameProblem(name);
  if (!problem.empty()) throw std::invalid_argument(prefix + field + " " + problem);
}

void checkNames(const std::string& prefix, const char* array, const std::vector<std::string>& names) {
  checkSize(prefix, array, names.size(), kMaxClassNames);
  for (std::size_t i = 0; i < names.size(); ++i) checkName(prefix, element(array, i), names[i]);
}

// "cort/group/<group>/<kind>" for the prefix of a group message's errors, with a group that may
// not be a name shown in a few bytes.
std::string groupTopic(const std::string& group, std::string (*topic_of)(const std::string&)) {
  return topic_of(nameProblem(group).empty() ? group : printable(group, 32));
}

void checkDetectionElements(const std::string& prefix, const std::vector<msg::Detection>& detections) {
  for (std::size_t i = 0; i < detections.size(); ++i) {
    if (const char* problem = nonFinite(detections[i].score()))
      throw std::invalid_argument(prefix + element("detections", i) + ".score" + problem);
    checkDetectionBox(detections[i].box(), prefix, i);
  }
}

void checkTrackElements(const std::string& prefix, const std::vector<msg::Track>& tracks) {
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    checkTrackBox(tracks[i].box(), prefix, i);
    if (static_cast<std::uint32_t>(tracks[i].state()) > static_cast<std::uint32_t>(TrackState::Deleted))
      throw std::invalid_argument(prefix + element("tracks", i) + ".state " + std::to_string(static_cast<std::uint32_t>(tracks[i].state())) +
                                  " is not a TrackState");
    if (static_cast<std::uint32_t>(tracks[i].stage()) > static_cast<std::uint32_t>(MatchStage::Appearance))
      throw std::invalid_argument(prefix + element("tracks", i) + ".stage " + std::to_string(static_cast<std::uint32_t>(tracks[i].stage())) +
                                  " is not a MatchStage");
  }
}

}  // namespace

std::string nameProblem(const std::string& name) {
  if (name.size() > kMaxName)
    return "is " + std::to_string(name.size()) + " bytes, longer than the limit of " + std::to_string(kMaxName);
  for (std::size_t i = 0; i < name.size(); ++i) {
    const auto byte = static_cast<unsigned char>(name[i]);
    if (byte < 0x20 || byte == 0x7f) return "holds a control character at " + std::to_string(i);
  }
  return {};
}

msg::DetectionFrame toDetectionsMessage(const Frame& frame, const StreamInfo& info) {
  checkStreamName(info.stream);
  msg::DetectionFrame m;
  m.stream(info.stream);
  m.frame(frame.number);
  m.stamp_ns(info.stamp_ns);
  m.width(info.width);
  m.height(info.height);
  m.detections().reserve(frame.detections.size());
  for (const Detection& d : frame.detections) {
    msg::Detection md;
    md.class_id(d.class_id);
    md.score(d.score);
    md.box(toBoxMessage(d.box));
    m.detections().push_back(std::move(md));
  }
  return m;
}

msg::EmbeddingFrame toEmbeddingsMessage(const Frame& frame, const std::string& stream, const std::string& model) {
  checkStreamName(stream);
  msg::EmbeddingFrame m;
  m.stream(stream);
  m.frame(frame.number);
  m.model(model);
  if (frame.hasEmbeddings()) {
    m.dimension(static_cast<std::uint32_t>(frame.embeddings.cols()));
    // EmbeddingMatrix is row-major, so its storage is already the wire layout.
    m.values().assign(frame.embeddings.data(), frame.embeddings.data() + frame.embeddings.size());
  }
  return m;
}

msg::EmbeddingFrame toEmbeddingsMessage(const Frame& frame, const std::string& stream, const std::string& model,
                                        const std::vector<int>& rows) {
  checkStreamName(stream);
  msg::EmbeddingFrame m;
  m.stream(stream);
  m.frame(frame.number);
  m.model(model);
  if (frame.hasEmbeddings()) {
    const auto dim = static_cast<std::size_t>(frame.embeddings.cols());
    m.dimension(static_cast<std::uint32_t>(dim));
    m.values().reserve(rows.size() * dim);
    for (int r : rows) {
      const float* row = frame.embeddings.row(r).data();
      m.values().insert(m.values().end(), row, row + dim);
    }
    m.detection_index().assign(rows.begin(), rows.end());
  }
  return m;
}

msg::EmbeddingRequest toEmbeddingRequest(const std::string& stream, std::int64_t frame, const std::vector<int>& rows) {
  checkStreamName(stream);
  msg::EmbeddingRequest m;
  m.stream(stream);
  m.frame(frame);
  m.detection_index().assign(rows.begin(), rows.end());
  return m;
}

namespace {
// A detection_index: at most kMaxDetections, ascending, unique, non-negative, below `count`.
void checkDetectionIndex(const std::string& prefix, const std::vector<std::int32_t>& index, std::size_t count) {
  checkSize(prefix, "detection_index", index.size(), kMaxDetections);
  for (std::size_t i = 0; i < index.size(); ++i) {
    const std::int32_t v = index[i];
    if (v < 0) throw std::invalid_argument(prefix + "detection_index[" + std::to_string(i) + "] is negative (" + std::to_string(v) + ")");
    if (i > 0 && v <= index[i - 1])
      throw std::invalid_argument(prefix + "detection_index[" + std::to_string(i) + "] (" + std::to_string(v) +
                                  ") is not above the one before (" + std::to_string(index[i - 1]) +
                                  "): indices must be ascending and unique");
    if (static_cast<std::size_t>(v) >= count)
      throw std::invalid_argument(prefix + "detection_index[" + std::to_string(i) + "] is " + std::to_string(v) +
                                  ", not below the " + std::to_string(count) + " detections");
  }
}
}  // namespace

void validate(const msg::EmbeddingRequest& request) {
  const std::string prefix = where(topic::kEmbeddingRequests, request.frame());
  checkStream(prefix, request.stream());
  checkDetectionIndex(prefix, request.detection_index(), kMaxDetections);
}

void validate(const msg::EmbeddingRequest& request, std::size_t detections) {
  validate(request);
  checkDetectionIndex(where(topic::kEmbeddingRequests, request.frame()), request.detection_index(), detections);
}

void validate(const msg::DetectionFrame& message) {
  const std::string prefix = where(topic::kDetections, message.frame());
  checkStream(prefix, message.stream());
  checkNames(prefix, "class_names", message.class_names());
  checkSize(prefix, "detections", message.detections().size(), kMaxDetections);
  checkDetectionElements(prefix, message.detections());
}

void validate(const msg::EmbeddingFrame& m) {
  const std::string prefix = where(topic::kEmbeddings, m.frame());
  checkStream(prefix, m.stream());
  checkName(prefix, "model", m.model());
  const std::uint32_t dimension = m.dimension();
  if (dimension > kMaxEmbeddingDimension)
    throw std::invalid_argument(prefix + "dimension " + std::to_string(dimension) + " is above the limit of " +
                                std::to_string(kMaxEmbeddingDimension));
  const auto& values = m.values();
  if (dimension == 0) {
    if (!values.empty()) throw std::invalid_argument(prefix + "dimension is 0 but values is not empty");
    return;
  }
  if (values.size() % dimension != 0)
    throw std::invalid_argument(prefix + "values has " + std::to_string(values.size()) +
                                " elements, not a multiple of dimension " + std::to_string(dimension));
  if (values.size() / dimension > kMaxDetections)
    throw std::invalid_argument(prefix + "more than " + std::to_string(kMaxDetections) + " rows");
  const auto& index = m.detection_index();
  if (!index.empty()) {
    checkDetectionIndex(prefix, index, kMaxDetections);
    if (values.size() / dimension != index.size())
      throw std::invalid_argument(prefix + "values has " + std::to_string(values.size() / dimension) + " rows for " +
                                  std::to_string(index.size()) + " detection_index entries");
  }
  for (std::size_t i = 0; i < values.size(); ++i)
    if (const char* problem = nonFinite(values[i]))
      throw std::invalid_argument(prefix + "values[" + std::to_string(i) + "]" + problem);
}

void validate(const msg::EmbeddingFrame& embeddings, const msg::DetectionFrame& detections) {
  const std::string prefix = where(topic::kEmbeddings, embeddings.frame());
  checkStream(prefix, embeddings.stream());
  checkName(prefix, "model", embeddings.model());
  if (embeddings.stream() != detections.stream())
    throw std::invalid_argument(prefix + "stream '" + embeddings.stream().to_string() + "' differs from the detections' '" +
                                detections.stream().to_string() + "'");
  if (embeddings.frame() != detections.frame())
    throw std::invalid_argument(prefix + "frame differs from the detections' frame " +
                                std::to_string(detections.frame()));
  const std::size_t count = detections.detections().size();
  const std::uint32_t dimension = embeddings.dimension();
  if (dimension > kMaxEmbeddingDimension)
    throw std::invalid_argument(prefix + "dimension " + std::to_string(dimension) + " is above the limit of " +
                                std::to_string(kMaxEmbeddingDimension));
  if (dimension == 0 && count > 0 && !embeddings.values().empty())
    throw std::invalid_argument(prefix + "dimension is 0 but values is not empty");
  const auto& index = embeddings.detection_index();
  if (!index.empty()) {
    if (dimension == 0) throw std::invalid_argument(prefix + "detection_index is not empty but dimension is 0");
    checkDetectionIndex(prefix, index, count);
  }
  const std::size_t rows = index.empty() ? count : index.size();
  const std::size_t expected = rows * dimension;
  if (embeddings.values().size() != expected)
    throw std::invalid_argument(prefix + "values has " + std::to_string(embeddings.values().size()) +
                                " elements, expected " + std::to_string(rows) +
                                (index.empty() ? " detections x " : " indexed detections x ") +
                                std::to_string(dimension) + " = " + std::to_string(expected));
  const auto& values = embeddings.values();
  for (std::size_t i = 0; i < values.size(); ++i)
    if (const char* problem = nonFinite(values[i]))
      throw std::invalid_argument(prefix + "values[" + std::to_string(i) + "]" + problem);
}

Frame toFrame(const msg::DetectionFrame& detections, const msg::EmbeddingFrame* embeddings) {
  validate(detections);
  Frame frame;
  frame.number = detections.frame();
  frame.detections.reserve(detections.detections().size());
  for (const msg::Detection& md : detections.detections())
    frame.detections.push_back(Detection{md.class_id(), md.score(), toBox(md.box())});
  if (embeddings != nullptr) {
    validate(*embeddings, detections);
    // dimension 0 means "no embeddings for this frame": track it IoU-only.
    const auto& index = embeddings->detection_index();
    if (embeddings->dimension() > 0 && !frame.detections.empty() && !index.empty()) {
      // Lazy re-ID: the listed rows are there, the others absent (zero, never read).
      const auto dim = static_cast<Eigen::Index>(embeddings->dimension());
      frame.embeddings = EmbeddingMatrix::Zero(static_cast<Eigen::Index>(frame.detections.size()), dim);
      frame.embedded.assign(frame.detections.size(), 0);
      for (std::size_t k = 0; k < index.size(); ++k) {
        frame.embeddings.row(index[k]) =
            Eigen::Map<const Eigen::Matrix<float, 1, Eigen::Dynamic>>(embeddings->values().data() + k * static_cast<std::size_t>(dim), dim);
        frame.embedded[static_cast<std::size_t>(index[k])] = 1;
      }
    } else if (embeddings->dimension() > 0 && !frame.detections.empty()) {
      frame.embeddings = Eigen::Map<const EmbeddingMatrix>(embeddings->values().data(),
                                                           static_cast<Eigen::Index>(frame.detections.size()),
                                                           static_cast<Eigen::Index>(embeddings->dimension()));
    }
  }
  return frame;
}

msg::Track toTrackMessage(const TrackReport& report, bool reported) {
  msg::Track m;
  m.id(report.id);
  m.class_id(report.class_id);
  m.box(toBoxMessage(report.box));
  m.vx(report.vx);
  m.vy(report.vy);
  m.state(static_cast<msg::TrackState>(report.state));
  m.reported(reported);
  m.age(report.age);
  m.hits(report.hits);
  m.misses(report.misses);
  m.detection_index(report.detection_index);
  m.stage(static_cast<msg::MatchStage>(report.stage));
  m.score(report.score);
  return m;
}

TrackReport toTrackReport(const msg::Track& m) {
  if (static_cast<std::uint32_t>(m.state()) > static_cast<std::uint32_t>(TrackState::Deleted))
    throw std::invalid_argument("track " + std::to_string(m.id()) + ": state " +
                                std::to_string(static_cast<std::uint32_t>(m.state())) +
                                " is not a TrackState");
  if (static_cast<std::uint32_t>(m.stage()) > static_cast<std::uint32_t>(MatchStage::Appearance))
    throw std::invalid_argument("track " + std::to_string(m.id()) + ": stage " +
                                std::to_string(static_cast<std::uint32_t>(m.stage())) +
                                " is not a MatchStage");
  TrackReport r;
  r.id = m.id();
  r.class_id = m.class_id();
  r.box = toBox(m.box());
  r.vx = m.vx();
  r.vy = m.vy();
  r.state = static_cast<TrackState>(m.state());
  r.age = m.age();
  r.hits = m.hits();
  r.misses = m.misses();
  r.detection_index = m.detection_index();
  r.stage = static_cast<MatchStage>(m.stage());
  r.score = m.score();
  return r;
}

msg::TrackFrame toTracksMessage(const FrameResult& result, const std::string& stream, std::int64_t stamp_ns,
                                bool iou_only, const OutputParams& output) {
  checkStreamName(stream);
  msg::TrackFrame m;
  m.stream(stream);
  m.frame(result.frame);
  m.stamp_ns(stamp_ns);
  m.iou_only(iou_only);
  msg::StageTimings& t = m.timings();
  t.predict_us(static_cast<float>(result.timings.predict_us));
  t.stage1_us(static_cast<float>(result.timings.stage1_us));
  t.stage2_us(static_cast<float>(result.timings.stage2_us));
  t.lifecycle_us(static_cast<float>(result.timings.lifecycle_us));
  t.match_wall_us(static_cast<float>(result.match_wall_us));
  t.total_us(static_cast<float>(result.total_us));
  m.tracks().reserve(result.tracks.size());
  for (const TrackReport& report : result.tracks) m.tracks().push_back(toTrackMessage(report, isReported(report, output)));
  return m;
}

void validate(const msg::TrackFrame& message) {
  const std::string prefix = where(topic::kTracks, message.frame());
  checkStream(prefix, message.stream());
  checkSize(prefix, "tracks", message.tracks().size(), kMaxTracks);
  checkTrackElements(prefix, message.tracks());
}

FrameResult toFrameResult(const msg::TrackFrame& message) {
  validate(message);
  FrameResult result;
  result.frame = message.frame();
  const msg::StageTimings& t = message.timings();
  result.timings.predict_us = t.predict_us();
  result.timings.stage1_us = t.stage1_us();
  result.timings.stage2_us = t.stage2_us();
  result.timings.lifecycle_us = t.lifecycle_us();
  result.match_wall_us = t.match_wall_us();
  result.total_us = t.total_us();
  result.tracks.reserve(message.tracks().size());
  for (const msg::Track& track : message.tracks()) result.tracks.push_back(toTrackReport(track));
  return result;
}

// --- class groups -----------------------------------------------------------------------------

msg::GroupFrameEntry toGroupFrameEntry(const Frame& frame, const std::vector<int>& detections) {
  msg::GroupFrameEntry m;
  m.frame(frame.number);
  m.detections().reserve(detections.size());
  m.detection_index().reserve(detections.size());
  const bool embeddings = frame.hasEmbeddings();
  const auto dim = embeddings ? static_cast<std::size_t>(frame.embeddings.cols()) : 0;
  m.dimension(static_cast<std::uint32_t>(dim));
  if (embeddings) m.embeddings().reserve(detections.size() * dim);
  for (int i : detections) {
    const Detection& d = frame.detections[static_cast<std::size_t>(i)];
    msg::Detection md;
    md.class_id(d.class_id);
    md.score(d.score);
    md.box(toBoxMessage(d.box));
    m.detections().push_back(std::move(md));
    m.detection_index().push_back(i);
    if (embeddings) {
      const float* row = frame.embeddings.row(i).data();
      m.embeddings().insert(m.embeddings().end(), row, row + dim);
    }
  }
  return m;
}

msg::GroupFrame toGroupFrameMessage(const Frame& frame, const std::vector<int>& detections, const std::string& stream,
                                    const std::string& group) {
  checkStreamName(stream);
  msg::GroupFrame m;
  m.stream(stream);
  m.group(group);
  m.frames().push_back(toGroupFrameEntry(frame, detections));
  return m;
}

namespace {

// What GroupFrame and GroupTracks have alike: the stream, the group, and the batch's frame
// numbers, strictly ascending (consecutive frames of one run, in order). Returns the prefix of
// the batch's errors ("<topic> frame <first>: ").
template <class Batch>
std::string checkBatchHeader(const Batch& message, const std::string& topic_name) {
  const auto& entries = message.frames();
  const std::string prefix =
      topic_name + (entries.empty() ? std::string() : " frame " + std::to_string(entries.front().frame())) + ": ";
  checkStream(prefix, message.stream());
  if (message.group().empty()) throw std::invalid_argument(prefix + "group is empty");
  checkName(prefix, "group", message.group());
  checkSize(prefix, "frames", entries.size(), kMaxBatchFrames);
  for (std::size_t i = 1; i < entries.size(); ++i)
    if (entries[i].frame() <= entries[i - 1].frame())
      throw std::invalid_argument(prefix + "frames[" + std::to_string(i) + "].frame " +
                                  std::to_string(entries[i].frame()) + " does not follow " +
                                  std::to_string(entries[i - 1].frame()));
  return prefix;
}

void validateEntry(const std::string& topic_name, const msg::GroupFrameEntry& entry) {
  const std::string prefix = where(topic_name.c_str(), entry.frame());
  const auto& dets = entry.detections();
  checkSize(prefix, "detections", dets.size(), kMaxDetections);
  const auto& index = entry.detection_index();
  if (index.size() != dets.size())
    throw std::invalid_argument(prefix + "detection_index has " + std::to_string(index.size()) + " elements, expected " +
                                std::to_string(dets.size()));
  for (std::size_t i = 0; i < index.size(); ++i) {
    if (index[i] < 0 || (i > 0 && index[i] <= index[i - 1]))
      throw std::invalid_argument(prefix + "detection_index[" + std::to_string(i) + "] " + std::to_string(index[i]) +
                                  " is negative or not ascending");
  }
  checkDetectionElements(prefix, dets);
  const std::uint32_t dim = entry.dimension();
  if (dim > kMaxEmbeddingDimension)
    throw std::invalid_argument(prefix + "dimension " + std::to_string(dim) + " is above the limit of " +
                                std::to_string(kMaxEmbeddingDimension));
  const auto& values = entry.embeddings();
  const std::size_t expected = static_cast<std::size_t>(dim) * dets.size();
  if (values.size() != expected)
    throw std::invalid_argument(prefix + "embeddings has " + std::to_string(values.size()) + " elements, expected " +
                                std::to_string(dets.size()) + " detections x " + std::to_string(dim) + " = " +
                                std::to_string(expected));
  for (std::size_t i = 0; i < values.size(); ++i)
    if (const char* problem = nonFinite(values[i]))
      throw std::invalid_argument(prefix + "embeddings[" + std::to_string(i) + "]" + problem);
}

}  // namespace

void validate(const msg::GroupFrame& message) {
  const std::string topic_name = groupTopic(message.group(), topic::groupFrames);
  const auto& entries = message.frames();
  const std::string prefix = checkBatchHeader(message, topic_name);
  if (message.end_of_stream() && !entries.empty())
    throw std::invalid_argument(prefix + "end_of_stream with " + std::to_string(entries.size()) +
                                " frames (an end of stream holds none)");
  std::size_t detections = 0;
  for (const msg::GroupFrameEntry& e : entries) detections += e.detections().size();
  if (detections > kMaxDetections)
    throw std::invalid_argument(prefix + "frames hold " + std::to_string(detections) +
                                " detections in all, more than the limit of " + std::to_string(kMaxDetections));
  for (const msg::GroupFrameEntry& e : entries) validateEntry(topic_name, e);
  if (message.resume().empty()) return;
  // A hand-back's state: of this very stream, run, group and configuration, taken before the
  // batch's first frame.
  const msg::GroupState& state = message.resume().front();
  if (entries.empty()) throw std::invalid_argument(prefix + "resume without a frame");
  if (state.stream() != message.stream() || state.run() != message.run() || state.group() != message.group() ||
      state.config_fingerprint() != message.config_fingerprint())
    throw std::invalid_argument(prefix + "resume is of another stream, run, group or configuration");
  if (state.stepped() && state.last_frame() >= entries.front().frame())
    throw std::invalid_argument(prefix + "resume is a state after frame " + std::to_string(state.last_frame()) +
                                ", not before the batch's first frame");
  validate(state);
}

Frame toGroupFrame(const msg::GroupFrameEntry& entry, std::vector<int>* detection_index) {
  Frame frame;
  frame.number = entry.frame();
  frame.detections.reserve(entry.detections().size());
  for (const msg::Detection& d : entry.detections()) {
    Detection det;
    det.class_id = d.class_id();
    det.score = d.score();
    det.box = toBox(d.box());
    frame.detections.push_back(det);
  }
  if (entry.dimension() > 0 && !entry.detections().empty()) {
    frame.embeddings = Eigen::Map<const EmbeddingMatrix>(entry.embeddings().data(),
                                                         static_cast<Eigen::Index>(entry.detections().size()),
                                                         static_cast<Eigen::Index>(entry.dimension()));
  }
  if (detection_index != nullptr) detection_index->assign(entry.detection_index().begin(), entry.detection_index().end());
  return frame;
}

msg::GroupTracksEntry toGroupTracksEntry(const std::vector<TrackReport>& reports, const StageTimings& timings,
                                         std::int64_t frame) {
  msg::GroupTracksEntry m;
  m.frame(frame);
  msg::StageTimings& t = m.timings();
  t.predict_us(static_cast<float>(timings.predict_us));
  t.stage1_us(static_cast<float>(timings.stage1_us));
  t.stage2_us(static_cast<float>(timings.stage2_us));
  t.lifecycle_us(static_cast<float>(timings.lifecycle_us));
  t.match_wall_us(static_cast<float>(timings.total_us()));
  t.total_us(static_cast<float>(timings.total_us()));
  m.tracks().reserve(reports.size());
  for (const TrackReport& r : reports) m.tracks().push_back(toTrackMessage(r, false));
  return m;
}

msg::GroupTracks toGroupTracksMessage(const std::vector<TrackReport>& reports, const StageTimings& timings,
                                      const std::string& stream, const std::string& group, std::int64_t frame) {
  checkStreamName(stream);
  msg::GroupTracks m;
  m.stream(stream);
  m.group(group);
  m.frames().push_back(toGroupTracksEntry(reports, timings, frame));
  return m;
}

void validateBatch(const msg::GroupTracks& message) {
  const auto& entries = message.frames();
  const std::string prefix = checkBatchHeader(message, groupTopic(message.group(), topic::groupTracks));
  std::size_t tracks = 0;
  for (const msg::GroupTracksEntry& e : entries) tracks += e.tracks().size();
  if (tracks > kMaxTracks)
    throw std::invalid_argument(prefix + "frames hold " + std::to_string(tracks) +
                                " tracks in all, more than the limit of " + std::to_string(kMaxTracks));
}

void validate(const msg::GroupTracksEntry& entry, const std::string& group) {
  const std::string topic_name = groupTopic(group, topic::groupTracks);
  const std::string prefix = where(topic_name.c_str(), entry.frame());
  const auto& tracks = entry.tracks();
  checkSize(prefix, "tracks", tracks.size(), kMaxTracks);
  checkTrackElements(prefix, tracks);
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    if (tracks[i].detection_index() < -1)
      throw std::invalid_argument(prefix + element("tracks", i) + ".detection_index " +
                                  std::to_string(tracks[i].detection_index()) + " is below -1");
  }
}

void validate(const msg::GroupTracks& message) {
  validateBatch(message);
  for (const msg::GroupTracksEntry& e : message.frames()) validate(e, message.group());
}

std::vector<TrackReport> toGroupReports(const msg::GroupTracksEntry& entry, const std::string& group,
                                        StageTimings* timings) {
  validate(entry, group);
  if (timings != nullptr) {
    *timings = StageTimings{};
    timings->predict_us = entry.timings().predict_us();
    timings->stage1_us = entry.timings().stage1_us();
    timings->stage2_us = entry.timings().stage2_us();
    timings->lifecycle_us = entry.timings().lifecycle_us();
  }
  std::vector<TrackReport> reports;
  reports.reserve(entry.tracks().size());
  for (const msg::Track& t : entry.tracks()) reports.push_back(toTrackReport(t));
  return reports;
}

void validate(const msg::SolverStatus& message) {
  const auto& id = message.solver_id();
  const std::string id_problem = processKeyProblem(std::string_view(id.c_str(), id.size()));
  if (!id_problem.empty())
    throw std::invalid_argument(std::string(topic::kSolverStatus) + ": solver_id '" + printable(id.c_str()) + "' " +
                                id_problem);
  const std::string prefix = std::string(topic::kSolverStatus) + " of solver " + id.to_string() + ": ";
  if (message.group().empty()) throw std::invalid_argument(prefix + "group is empty");
  checkName(prefix, "group", message.group());
  checkName(prefix, "host", message.host());
}

void validate(const msg::Image& message) {
  const std::string prefix = where(topic::kImages, message.frame());
  checkStream(prefix, message.stream());
  const std::uint32_t w = message.width(), h = message.height();
  if (w == 0 || h == 0 || w > kMaxImageSide || h > kMaxImageSide)
    throw std::invalid_argument(prefix + "size " + std::to_string(w) + "x" + std::to_string(h) + " is outside 1.." +
                                std::to_string(kMaxImageSide) + " per side");
  const std::size_t bytes = message.data().size();
  if (message.encoding() == "bgr8") {
    const std::size_t expected = std::size_t{w} * h * 3;
    if (bytes != expected)
      throw std::invalid_argument(prefix + "bgr8 data of " + std::to_string(bytes) + " bytes, not " +
                                  std::to_string(w) + "x" + std::to_string(h) + "x3 = " + std::to_string(expected));
  } else if (message.encoding() == "jpeg") {
    if (bytes == 0 || bytes > kMaxImageBytes)
      throw std::invalid_argument(prefix + "jpeg data of " + std::to_string(bytes) + " bytes (1.." +
                                  std::to_string(kMaxImageBytes) + ")");
  } else {
    throw std::invalid_argument(prefix + "encoding '" + printable(message.encoding()) + "' is neither bgr8 nor jpeg");
  }
}

}  // namespace cort::dds
