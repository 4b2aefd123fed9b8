#include "live_view.hpp"

#include <algorithm>
#include <iostream>
#include <iterator>
#include <stdexcept>
#include <utility>

#include <nlohmann/json.hpp>

#include "cort/dds/convert.hpp"
#include "cort/dds/message_keys.hpp"
#include "cort/dds/qos.hpp"
#include "cort/dds/shutdown_signal.hpp"
#include "cort/dds/tracker_configuration.hpp"
#include "cort/vision/image_message.hpp"

namespace cort::tools {

namespace {
using namespace std::chrono_literals;
}  // namespace

LiveView::LiveView(LiveViewOptions options, std::unique_ptr<detector::FrameSource> source, ViewOutput& output)
    : options_(std::move(options)),
      output_(output),
      log_(options_.log ? *options_.log : std::cerr),
      warnings_(log_, "cort-view: "),
      source_(std::move(source)),
      next_source_frame_(options_.first_frame),
      overlay_(options_.trail),
      participant_("cort-view", options_.domain, options_.security) {
  tracks_ = std::make_unique<dds::Reader<msg::TrackFrame, msg::TrackFramePubSubType>>(participant_, dds::topic::kTracks,
                                                                                       dds::tracksQos());
  configs_ = std::make_unique<dds::Reader<msg::TrackerConfiguration, msg::TrackerConfigurationPubSubType>>(
      participant_, dds::topic::kTrackerConfig, dds::trackerConfigQos());
  // RELIABLE: the viewer draws every frame (as cort-reid embeds every one).
  if (!source_)
    images_ = std::make_unique<dds::Reader<msg::Image, msg::ImagePubSubType>>(
        participant_, dds::topic::kImages, dds::imagesQos(dds::Reliability::Reliable));
  summary_.domain = participant_.domainId();
  summary_.stream = options_.stream;
}

LiveView::~LiveView() = default;

bool LiveView::finished() const {
  return stop_ || dds::shutdownRequested() || summary_.ended || source_ended_ ||
         (options_.max_frames > 0 && summary_.frames >= options_.max_frames);
}

void LiveView::run() {
  if (options_.progress)
    log_ << "cort-view: domain " << summary_.domain << ", drawing "
         << (options_.stream.empty() ? std::string("the first stream") : "stream '" + options_.stream + "'")
         << " of " << dds::topic::kTracks << " over " << (source_ ? source_->name() : std::string(dds::topic::kImages))
         << "\n";
  auto last_input = Clock::now();
  bool any_input = false;
  while (!finished()) {
    takeConfigurations(0ms);
    bool got = false;
    if (auto t = tracks_->take(images_ ? 2ms : 5ms)) onTracks(*t), got = true;
    if (images_ && !finished())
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
  output_.close();
  // What never joined is counted, never silently gone.
  summary_.dropped_tracks += pending_tracks_.size();
  summary_.dropped_images += pending_images_.size();
  pending_tracks_.clear();
  pending_images_.clear();
  summary_.dds_dropped = tracks_->dropped() + (images_ ? images_->dropped() : 0);
  summary_.dds_lost = tracks_->lost() + (images_ ? images_->lost() : 0);
  summary_.refused = tracks_->refused() + configs_->refused() + (images_ ? images_->refused() : 0);
  const double span = std::chrono::duration<double>(last_drawn_at_ - first_drawn_).count();
  summary_.fps = summary_.frames > 1 && span > 0 ? static_cast<double>(summary_.frames - 1) / span : 0.0;
  summary_.interrupted = stop_ || dds::shutdownRequested();
}

void LiveView::takeConfigurations(std::chrono::milliseconds timeout) {
  for (auto m = configs_->take(timeout); m; m = configs_->take(0ms)) {
    if (tables_.count(m->fingerprint()) != 0) continue;
    try {
      dds::validate(*m);  // bounded before use
      ClassNames classes(m->class_names());  // throws for an empty or a repeated name
      if (tables_.size() >= kMaxConfigurations) tables_.erase(tables_.begin());
      tables_.emplace(m->fingerprint(), std::move(classes));
    } catch (const std::invalid_argument& e) {
      warnings_.print("invalid_configuration", [&] { return std::string("ignored: ") + e.what(); });
    }
  }
}

bool LiveView::ownStream(const std::string& stream) {
  if (summary_.stream.empty()) summary_.stream = stream;
  if (stream == summary_.stream) return true;
  ++summary_.other_streams;
  return false;
}

void LiveView::onTracks(const msg::TrackFrame& message) {
  if (!ownStream(message.stream().to_string())) return;
  ++summary_.track_messages;
  if (message.end_of_stream()) {
    // The images of the frames still waiting were published before their tracks; those queued
    // behind this message are drawn before the end.
    while (images_ && !pending_tracks_.empty() && !stop_ && !dds::shutdownRequested()) {
      auto image = images_->take(kEndOfStreamImageWait);
      if (!image) break;
      onImage(*image);
    }
    summary_.ended = true;
    return;
  }
  const std::int64_t frame = message.frame();
  std::vector<io::TrackedBox> rows;
  try {
    dds::validate(message);
    rows = rowsOf(message);
  } catch (const std::invalid_argument& e) {
    ++summary_.invalid_tracks;
    warnings_.print("invalid_tracks", [&] { return std::string("skipped: ") + e.what() + " (counted: invalid_tracks)"; });
    return;
  }
  if (source_) {
    drawFromSource(frame, rows);
    return;
  }
  if (frame <= last_drawn_) {
    ++summary_.dropped_tracks;
    return;
  }
  pending_tracks_[frame] = std::move(rows);
  if (pending_tracks_.size() > options_.max_pending) pending_tracks_.erase(pending_tracks_.begin()), ++summary_.dropped_tracks;
  join(frame);
}

std::vector<io::TrackedBox> LiveView::rowsOf(const msg::TrackFrame& message) {
  const bool any_row = std::any_of(message.tracks().begin(), message.tracks().end(),
                                   [](const msg::Track& t) { return t.reported(); });
  std::vector<io::TrackedBox> rows;
  if (!any_row) return rows;
  const std::uint64_t fingerprint = message.config_fingerprint();
  auto table = tables_.find(fingerprint);
  // The configuration is TRANSIENT_LOCAL and comes at matching; a frame may still beat it. Each
  // fingerprint is waited for once: after that, its frames are drawn at once, unnamed.
  if (table == tables_.end() && given_up_.count(fingerprint) == 0) {
    for (const auto deadline = Clock::now() + kConfigurationWait; table == tables_.end() && Clock::now() < deadline;) {
      if (stop_ || dds::shutdownRequested()) break;
      takeConfigurations(50ms);
      table = tables_.find(fingerprint);
    }
    if (table == tables_.end()) {
      if (given_up_.size() >= kMaxConfigurations) given_up_.erase(given_up_.begin());
      given_up_.insert(fingerprint);
    }
  }
  if (table == tables_.end()) {
    ++summary_.unnamed_frames;
    warnings_.print("unnamed", [&] {
      return dds::printable(message.stream().c_str()) + " frame " + std::to_string(message.frame()) + ": no " +
             dds::topic::kTrackerConfig + " with its fingerprint " +
             config::formatFingerprint(fingerprint) +
             " arrived, so its tracks are drawn without class names (counted: unnamed_frames)";
    });
  }
  for (const msg::Track& t : message.tracks()) {
    if (!t.reported()) continue;
    const TrackReport report = dds::toTrackReport(t);
    io::TrackedBox row;
    row.frame = message.frame();
    row.id = static_cast<std::int64_t>(report.id);
    if (table != tables_.end() && report.class_id >= 0 && static_cast<std::size_t>(report.class_id) < table->second.size())
      row.type = table->second.name(report.class_id);
    row.box = report.box;
    row.score = report.score;
    rows.push_back(std::move(row));
  }
  return rows;
}

void LiveView::drawFromSource(std::int64_t frame, const std::vector<io::TrackedBox>& rows) {
  if (frame < next_source_frame_) {
    ++summary_.out_of_order;
    warnings_.print("out_of_order", [&] {
      return summary_.stream + " frame " + std::to_string(frame) + ": at or before a frame drawn already (frame " +
             std::to_string(next_source_frame_ - 1) + "), skipped (counted: out_of_order)";
    });
    return;
  }
  cv::Mat image;
  std::int64_t number = 0;
  while (next_source_frame_ <= frame && !finished()) {
    if (!source_->read(image, number)) {
      source_ended_ = true;
      ++summary_.beyond_source;
      log_ << "cort-view: " << summary_.stream << " frame " << frame << " is past the last image of " << source_->name()
           << " (" << (next_source_frame_ - options_.first_frame) << " images): stopping\n";
      return;
    }
    const std::int64_t f = next_source_frame_++;
    if (f < frame) {
      ++summary_.frames_without_tracks;
      draw(image, f, {});
    } else {
      draw(image, f, rows);
    }
  }
}

void LiveView::onImage(const msg::Image& message) {
  if (!ownStream(message.stream().to_string())) return;
  cv::Mat image;
  try {
    image = vision::fromImageMessage(message);
  } catch (const std::invalid_argument& e) {
    ++summary_.invalid_images;
    warnings_.print("invalid_images", [&] { return std::string("skipped: ") + e.what() + " (counted: invalid_images)"; });
    return;
  }
  ++summary_.images;
  const std::int64_t frame = message.frame();
  if (frame <= last_drawn_) {
    ++summary_.dropped_images;
    return;
  }
  pending_images_[frame] = std::move(image);
  if (pending_images_.size() > options_.max_pending) pending_images_.erase(pending_images_.begin()), ++summary_.dropped_images;
  join(frame);
}

void LiveView::join(std::int64_t frame) {
  const auto t = pending_tracks_.find(frame);
  const auto i = pending_images_.find(frame);
  if (t == pending_tracks_.end() || i == pending_images_.end()) return;
  draw(i->second, frame, t->second);
  // Everything older on either side will never join: each topic arrives in order.
  const auto older = [&](auto& map, std::uint64_t& dropped) {
    const auto end = map.upper_bound(frame);
    dropped += static_cast<std::uint64_t>(std::distance(map.begin(), end)) - 1;
    map.erase(map.begin(), end);
  };
  older(pending_tracks_, summary_.dropped_tracks);
  older(pending_images_, summary_.dropped_images);
}

void LiveView::draw(cv::Mat& image, std::int64_t frame, const std::vector<io::TrackedBox>& rows) {
  overlay_.draw(image, frame, rows);
  output_.write(image, frame);
  const auto now = Clock::now();
  if (summary_.frames++ == 0) first_drawn_ = now;
  last_drawn_at_ = now;
  summary_.rows += rows.size();
  last_drawn_ = frame;
}

nlohmann::json toJson(const LiveViewSummary& s) {
  return {{"domain", s.domain},
          {"stream", s.stream},
          {"frames", s.frames},
          {"track_messages", s.track_messages},
          {"rows", s.rows},
          {"images", s.images},
          {"frames_without_tracks", s.frames_without_tracks},
          {"dropped_images", s.dropped_images},
          {"dropped_tracks", s.dropped_tracks},
          {"invalid_tracks", s.invalid_tracks},
          {"invalid_images", s.invalid_images},
          {"out_of_order", s.out_of_order},
          {"beyond_source", s.beyond_source},
          {"other_streams", s.other_streams},
          {"unnamed_frames", s.unnamed_frames},
          {"dds_dropped", s.dds_dropped},
          {"dds_lost", s.dds_lost},
          {"refused", s.refused},
          {"ended", s.ended},
          {"interrupted", s.interrupted},
          {"fps", s.fps}};
}

}  // namespace cort::tools
