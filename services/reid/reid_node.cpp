#include "reid_node.hpp"

#include <iostream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "cort/dds/convert.hpp"
#include "cort/dds/message_keys.hpp"
#include "cort/dds/shutdown_signal.hpp"
#include "cort/vision/image_message.hpp"

namespace cort::reid {

namespace {
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
}  // namespace

ReidNode::ReidNode(ReidNodeOptions options)
    : options_(std::move(options)),
      log_(options_.log ? *options_.log : std::cerr),
      warnings_(log_, "cort-reid: "),
      embedder_(makeEmbedder(options_.embedder)),
      participant_("cort-reid", options_.domain, options_.security) {
  const auto streams = static_cast<std::int32_t>(options_.max_streams);
  detections_ = std::make_unique<dds::Reader<msg::DetectionFrame, msg::DetectionFramePubSubType>>(
      participant_, dds::topic::kDetections, dds::detectionsQos().withMaxStreams(streams));
  images_ = std::make_unique<dds::Reader<msg::Image, msg::ImagePubSubType>>(
      participant_, dds::topic::kImages, dds::imagesQos(options_.image_reliability).withMaxStreams(streams));
  embeddings_ = std::make_unique<dds::Writer<msg::EmbeddingFrame, msg::EmbeddingFramePubSubType>>(
      participant_, dds::topic::kEmbeddings, dds::embeddingsQos().withMaxStreams(streams));
  summary_.domain = participant_.domainId();
}

ReidNode::~ReidNode() = default;

bool ReidNode::stopping() const { return stop_ || dds::shutdownRequested(); }

void ReidNode::run() {
  if (options_.progress)
    log_ << "cort-reid: domain " << summary_.domain << ", model " << embedder_->model() << " (" << embedder_->dimension()
         << " dimensions), waiting for cort/detections and cort/images\n";
  auto last_input = Clock::now();
  bool any_input = false;
  while (!stopping()) {
    if (options_.max_frames > 0 && summary_.frames >= options_.max_frames) break;
    bool got = false;
    if (auto d = detections_->take(2ms)) onDetections(std::move(*d)), got = true;
    if (auto i = images_->take(got ? 0ms : 2ms)) onImage(*i), got = true;
    const auto now = Clock::now();
    if (got) {
      last_input = now;
      any_input = true;
    } else if (any_input && options_.idle_timeout_s > 0 &&
               now - last_input > std::chrono::duration<double>(options_.idle_timeout_s)) {
      break;
    }
  }
  (void)embeddings_->waitForAcknowledgments(5s);
  summary_.embed_ms = summary_.frames > 0 ? embed_ms_total_ / static_cast<double>(summary_.frames) : 0.0;
  summary_.interrupted = stopping();
}

ReidNode::StreamState* ReidNode::stateOf(const std::string& stream, std::int64_t frame) {
  auto it = streams_.find(stream);
  if (it != streams_.end()) return &it->second;
  if (streams_.size() >= options_.max_streams) {
    ++summary_.refused_streams;
    warnings_.print("refused_stream", [&] {
      return "refused: stream '" + dds::printable(stream) + "' frame " + std::to_string(frame) + ": this cort-reid holds " +
             std::to_string(options_.max_streams) + " streams (--max-streams) (counted: refused_streams)";
    });
    return nullptr;
  }
  return &streams_[stream];
}

void ReidNode::onDetections(msg::DetectionFrame message) {
  const std::string stream = message.stream().to_string();
  if (message.end_of_stream()) {
    if (streams_.erase(stream) > 0) ++summary_.ends;
    msg::EmbeddingFrame key;
    key.stream(stream);
    embeddings_->unregisterWhenAcknowledged(key);
    return;
  }
  try {
    dds::validate(message);
  } catch (const std::invalid_argument& e) {
    ++summary_.invalid_detections;
    warnings_.print("invalid_detections", [&] { return std::string("skipped: ") + e.what() + " (counted: invalid_detections)"; });
    return;
  }
  StreamState* s = stateOf(stream, message.frame());
  if (s == nullptr) return;
  const std::int64_t frame = message.frame();
  s->detections[frame] = std::move(message);
  if (s->detections.size() > options_.max_pending) s->detections.erase(s->detections.begin()), ++summary_.unjoined;
  join(stream, *s, frame);
}

void ReidNode::onImage(const msg::Image& message) {
  cv::Mat image;
  try {
    image = vision::fromImageMessage(message);
  } catch (const std::invalid_argument& e) {
    ++summary_.invalid_images;
    warnings_.print("invalid_images", [&] { return std::string("skipped: ") + e.what() + " (counted: invalid_images)"; });
    return;
  }
  const std::string stream = message.stream().to_string();
  StreamState* s = stateOf(stream, message.frame());
  if (s == nullptr) return;
  s->images[message.frame()] = std::move(image);
  if (s->images.size() > options_.max_pending) s->images.erase(s->images.begin()), ++summary_.unjoined;
  join(stream, *s, message.frame());
}

void ReidNode::join(const std::string& stream, StreamState& s, std::int64_t frame) {
  const auto d = s.detections.find(frame);
  const auto i = s.images.find(frame);
  if (d == s.detections.end() || i == s.images.end()) return;
  const auto start = Clock::now();
  const msg::DetectionFrame& detections = d->second;
  msg::EmbeddingFrame out;
  out.stream(stream);
  out.frame(frame);
  out.model(embedder_->model());
  std::vector<Box> boxes;
  boxes.reserve(detections.detections().size());
  for (const msg::Detection& det : detections.detections()) {
    const auto& b = det.box();
    boxes.push_back(Box{b.x1(), b.y1(), b.x2(), b.y2()});
  }
  cv::Mat rows;
  embedder_->embed(i->second, boxes, rows);
  out.dimension(boxes.empty() ? 0u : static_cast<std::uint32_t>(embedder_->dimension()));
  out.values().assign(rows.ptr<float>(), rows.ptr<float>() + rows.total());
  embed_ms_total_ += std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  if (!embeddings_->write(out))
    throw std::runtime_error(embeddings_->describeFailure(out, stream) + ", frame " + std::to_string(frame) + " not published");
  ++summary_.frames;
  summary_.embeddings += detections.detections().size();
  // Everything older on either side will never join: each topic arrives in order.
  const auto older = [&](auto& map) {
    const auto end = map.upper_bound(frame);
    summary_.unjoined += static_cast<std::uint64_t>(std::distance(map.begin(), end)) - 1;
    map.erase(map.begin(), end);
  };
  older(s.detections);
  older(s.images);
}

nlohmann::json toJson(const ReidSummary& s) {
  return {{"domain", s.domain},
          {"frames", s.frames},
          {"embeddings", s.embeddings},
          {"unjoined", s.unjoined},
          {"invalid_images", s.invalid_images},
          {"invalid_detections", s.invalid_detections},
          {"refused_streams", s.refused_streams},
          {"ends", s.ends},
          {"embed_ms", s.embed_ms},
          {"interrupted", s.interrupted}};
}

}  // namespace cort::reid
