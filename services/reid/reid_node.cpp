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
  if (options_.mode == ReidMode::Lazy)
    requests_ = std::make_unique<dds::Reader<msg::EmbeddingRequest, msg::EmbeddingRequestPubSubType>>(
        participant_, dds::topic::kEmbeddingRequests, dds::embeddingRequestsQos().withMaxStreams(streams));
  summary_.domain = participant_.domainId();
  health_ = std::make_unique<dds::HealthPublisher>(participant_, "cort-reid", options_.health_period_s);
}

dds::HealthFigures ReidNode::healthFigures() const {
  dds::HealthFigures f;
  f.frames = summary_.frames;
  f.dropped = detections_->dropped() + images_->dropped() + (requests_ ? requests_->dropped() : 0);
  f.lost = detections_->lost() + images_->lost() + (requests_ ? requests_->lost() : 0);
  f.invalid = summary_.invalid_images + summary_.invalid_detections + summary_.invalid_requests +
              summary_.refused_streams + detections_->refused() + images_->refused() +
              (requests_ ? requests_->refused() : 0);
  return f;
}

ReidNode::~ReidNode() = default;

bool ReidNode::stopping() const { return stop_ || dds::shutdownRequested(); }

void ReidNode::run() {
  if (options_.progress)
    log_ << "cort-reid: domain " << summary_.domain << ", model " << embedder_->model() << " (" << embedder_->dimension()
         << " dimensions), " << (options_.mode == ReidMode::Lazy ? "lazy (on cort/embedding_requests)" : "eager")
         << ", waiting for cort/detections and cort/images\n";
  auto last_input = Clock::now();
  bool any_input = false;
  while (!stopping()) {
    if (options_.max_frames > 0 && summary_.frames >= options_.max_frames) break;
    bool got = false;
    if (auto d = detections_->take(2ms)) onDetections(std::move(*d)), got = true;
    if (auto i = images_->take(got ? 0ms : 2ms)) onImage(*i), got = true;
    if (requests_)
      while (auto r = requests_->take(0ms)) onRequest(*r), got = true;
    const auto now = Clock::now();
    if (got) {
      last_input = now;
      any_input = true;
    } else if (any_input && options_.idle_timeout_s > 0 &&
               now - last_input > std::chrono::duration<double>(options_.idle_timeout_s)) {
      break;
    }
    health_->poll([this] { return healthFigures(); });
  }
  health_->stop(healthFigures());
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
  if (options_.mode == ReidMode::Lazy) {
    s.joined[frame] = StreamState::Joined{std::move(d->second), std::move(i->second)};
    s.last_joined = frame;  // by arrival: a restarted stream starts again lower
    if (s.joined.size() > options_.max_pending) s.joined.erase(s.joined.begin()), ++summary_.joined_dropped;
  } else {
    publish(stream, frame, d->second, i->second, nullptr);
  }
  // Everything older on either side will never join: each topic arrives in order.
  const auto older = [&](auto& map) {
    const auto end = map.upper_bound(frame);
    summary_.unjoined += static_cast<std::uint64_t>(std::distance(map.begin(), end)) - 1;
    map.erase(map.begin(), end);
  };
  older(s.detections);
  older(s.images);
  if (options_.mode == ReidMode::Lazy) {
    // Requests for older frames that are not held never will be answerable.
    while (!s.requests.empty() && s.requests.begin()->first < frame) {
      const std::int64_t old = s.requests.begin()->first;
      if (s.joined.count(old) != 0) break;  // cannot be: answered when it joined; keeps the loop safe
      s.requests.erase(s.requests.begin());
      ++summary_.requests_without_frame;
      publishEmpty(stream, old);
    }
    answer(stream, s, frame);
  }
}

void ReidNode::onRequest(const msg::EmbeddingRequest& request) {
  ++summary_.requests;
  try {
    dds::validate(request);
  } catch (const std::invalid_argument& e) {
    ++summary_.invalid_requests;
    warnings_.print("invalid_requests", [&] { return std::string("skipped: ") + e.what() + " (counted: invalid_requests)"; });
    return;
  }
  const std::string stream = request.stream().to_string();
  StreamState* s = stateOf(stream, request.frame());
  if (s == nullptr) return;
  const std::int64_t frame = request.frame();
  // Requests come in frame order: older joined frames will not be asked for.
  while (!s->joined.empty() && s->joined.begin()->first < frame) s->joined.erase(s->joined.begin());
  if (s->joined.count(frame) == 0 && frame <= s->last_joined) {
    ++summary_.requests_without_frame;
    warnings_.print("requests_without_frame", [&] {
      return "answered empty: cort/embedding_requests stream '" + dds::printable(stream) + "' frame " +
             std::to_string(frame) + ": the frame's detections and image are not here (counted: requests_without_frame)";
    });
    publishEmpty(stream, frame);
    return;
  }
  s->requests[frame] = request;
  if (s->requests.size() > options_.max_pending) {
    const std::int64_t old = s->requests.begin()->first;
    s->requests.erase(s->requests.begin());
    ++summary_.requests_without_frame;
    publishEmpty(stream, old);
  }
  answer(stream, *s, frame);
}

void ReidNode::answer(const std::string& stream, StreamState& s, std::int64_t frame) {
  const auto r = s.requests.find(frame);
  const auto j = s.joined.find(frame);
  if (r == s.requests.end() || j == s.joined.end()) return;
  try {
    dds::validate(r->second, j->second.detections.detections().size());
  } catch (const std::invalid_argument& e) {
    ++summary_.invalid_requests;
    warnings_.print("invalid_requests", [&] { return std::string("answered empty: ") + e.what() + " (counted: invalid_requests)"; });
    publishEmpty(stream, frame);
    s.requests.erase(r);
    return;
  }
  publish(stream, frame, j->second.detections, j->second.image, &r->second.detection_index());
  ++summary_.requests_answered;
  s.requests.erase(r);
  s.joined.erase(j);
}

void ReidNode::publish(const std::string& stream, std::int64_t frame, const msg::DetectionFrame& detections,
                       const cv::Mat& image, const std::vector<std::int32_t>* rows) {
  const auto start = Clock::now();
  // The rows to embed: those asked for (lazy) or all (eager), less those over a class's limit.
  std::vector<std::int32_t>& chosen = chosen_scratch_;
  chosen.clear();
  if (options_.limits.empty()) {
    if (rows) chosen = *rows;
    else for (std::size_t k = 0; k < detections.detections().size(); ++k) chosen.push_back(static_cast<std::int32_t>(k));
  } else {
    std::vector<Detection>& candidates = candidates_scratch_;
    std::vector<std::int32_t>& where = where_scratch_;
    candidates.clear();
    where.clear();
    const auto add = [&](std::size_t k) {
      const msg::Detection& d = detections.detections()[k];
      candidates.push_back(Detection{d.class_id(), d.score(), Box{}});
      where.push_back(static_cast<std::int32_t>(k));
    };
    if (rows) for (std::int32_t r : *rows) add(static_cast<std::size_t>(r));
    else for (std::size_t k = 0; k < detections.detections().size(); ++k) add(k);
    std::size_t skipped = 0;
    for (std::size_t c : selectForEmbedding(candidates, ClassNames(detections.class_names()), options_.limits, &skipped))
      chosen.push_back(where[c]);
    summary_.limited += skipped;
  }
  std::vector<Box>& boxes = boxes_scratch_;
  boxes.clear();
  for (std::int32_t r : chosen) {
    const auto& b = detections.detections()[static_cast<std::size_t>(r)].box();
    boxes.push_back(Box{b.x1(), b.y1(), b.x2(), b.y2()});
  }
  cv::Mat values;
  embedder_->embed(image, boxes, values);
  msg::EmbeddingFrame out;
  out.stream(stream);
  out.frame(frame);
  out.model(embedder_->model());
  out.dimension(boxes.empty() ? 0u : static_cast<std::uint32_t>(embedder_->dimension()));
  out.values().assign(values.ptr<float>(), values.ptr<float>() + values.total());
  // An answer to a request always lists its rows; an eager frame only when some were left out.
  if (!boxes.empty() && (rows || chosen.size() < detections.detections().size())) out.detection_index(chosen);
  embed_ms_total_ += std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  health_->addLatency(std::chrono::duration<double, std::micro>(Clock::now() - start).count());
  if (!embeddings_->write(out))
    throw std::runtime_error(embeddings_->describeFailure(out, stream) + ", frame " + std::to_string(frame) + " not published");
  ++summary_.frames;
  summary_.embeddings += chosen.size();
}

void ReidNode::publishEmpty(const std::string& stream, std::int64_t frame) {
  msg::EmbeddingFrame out;
  out.stream(stream);
  out.frame(frame);
  out.model(embedder_->model());
  if (!embeddings_->write(out))
    throw std::runtime_error(embeddings_->describeFailure(out, stream) + ", frame " + std::to_string(frame) + " not published");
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
          {"requests", s.requests},
          {"requests_answered", s.requests_answered},
          {"requests_without_frame", s.requests_without_frame},
          {"invalid_requests", s.invalid_requests},
          {"joined_dropped", s.joined_dropped},
          {"limited", s.limited},
          {"interrupted", s.interrupted}};
}

}  // namespace cort::reid
