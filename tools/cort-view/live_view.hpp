#pragma once
// LiveView: cort-view --live. Subscribes to cort/tracks (and cort/tracker_config for the class
// names), draws each frame's tracks of one stream as the offline cort-view draws a result file's
// rows (the tracks the tracker marks reported, Track.reported: a recorded file's rows), and writes
// the video and snapshots as frames come (ViewOutput).
//
// The pixels come from one of two places:
//   - a FrameSource (the video or folder the detector read): the image of frame F is the
//     source's image F - first_frame. Images the tracks skip are drawn without tracks, as the
//     offline viewer draws frames a result file has no rows for, and counted (frames_without_tracks).
//   - cort/images (cort-detector --publish-images): images and tracks are joined by frame. Each
//     side waits for the other, at most `max_pending` frames (the oldest then goes, counted:
//     dropped_images, dropped_tracks); a frame joined means the older unjoined ones never will
//     be (each topic arrives in order), so they go, counted the same way.
//
// One stream is drawn: `stream`, or else the first one whose tracks arrive; the others' messages
// are counted (other_streams). A frame whose tracker configuration has not arrived waits for it
// at most kConfigurationWait (once per configuration), then is drawn without class names
// (counted: unnamed_frames), as are the later frames of that configuration until it comes.
//
// run() ends on the stream's end_of_stream (with cort/images: once the images its waiting
// frames await have come, each within kEndOfStreamImageWait), after `max_frames` frames drawn, after
// `idle_timeout_s` without input (once some came), at the end of the FrameSource, on stop() or
// SIGINT/SIGTERM.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <iosfwd>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>
#include <opencv2/core.hpp>

#include "cort/app/rate_limited_log.hpp"
#include "cort/dds/participant.hpp"
#include "cort/dds/topic_io.hpp"
#include "cort/detector/frame_source.hpp"
#include "cort/io/sequence.hpp"
#include "cort/tracker/class_names.hpp"
#include "cortPubSubTypes.h"
#include "track_overlay.hpp"
#include "view_output.hpp"

namespace cort::tools {

struct LiveViewOptions {
  int domain = -1;
  std::string security;
  std::string stream;               // empty: the first stream whose tracks arrive
  std::int64_t first_frame = 0;     // the frame number of the source's first image
  std::uint64_t max_frames = 0;     // stop after N frames drawn; 0: no limit
  double idle_timeout_s = 0.0;      // stop S seconds after the last input, once some came; 0: never
  std::size_t max_pending = 64;     // unjoined frames per side (cort/images)
  int trail = 30;
  bool progress = true;
  std::ostream* log = nullptr;      // nullptr = std::cerr
};

struct LiveViewSummary {
  int domain = 0;
  std::string stream;
  std::uint64_t frames = 0;            // frames drawn and written
  std::uint64_t track_messages = 0;    // cort/tracks samples of the stream, end_of_stream included
  std::uint64_t rows = 0;              // boxes drawn
  std::uint64_t images = 0;            // cort/images samples of the stream
  std::uint64_t frames_without_tracks = 0;  // source images drawn bare: the tracks skipped them
  std::uint64_t dropped_images = 0, dropped_tracks = 0;  // unjoined (cort/images)
  std::uint64_t invalid_tracks = 0, invalid_images = 0;
  std::uint64_t out_of_order = 0;      // track frames at or before one drawn already (source mode)
  std::uint64_t beyond_source = 0;     // track frames past the source's last image
  std::uint64_t other_streams = 0;     // messages of streams not drawn
  std::uint64_t unnamed_frames = 0;    // drawn without class names: no configuration came
  std::uint64_t dds_dropped = 0, dds_lost = 0, refused = 0;  // the readers' counts
  bool ended = false;                  // the stream's end_of_stream came
  bool interrupted = false;
  double fps = 0.0;                    // frames drawn per second, first to last
};

class LiveView {
 public:
  // `source`: the images the tracks were made from (a folder or video); null: cort/images.
  // Creates the participant and readers. Throws std::runtime_error when they cannot be made.
  LiveView(LiveViewOptions options, std::unique_ptr<detector::FrameSource> source, ViewOutput& output);
  ~LiveView();
  LiveView(const LiveView&) = delete;
  LiveView& operator=(const LiveView&) = delete;

  // Throws std::runtime_error when the output cannot be written or the source fails.
  void run();
  void stop() { stop_ = true; }
  const LiveViewSummary& summary() const { return summary_; }

  static constexpr std::chrono::milliseconds kConfigurationWait{2000};
  static constexpr std::size_t kMaxConfigurations = 64;
  // At end_of_stream, how long each image still awaited by a frame's tracks may take to come.
  static constexpr std::chrono::milliseconds kEndOfStreamImageWait{500};

 private:
  using Clock = std::chrono::steady_clock;
  bool finished() const;
  void takeConfigurations(std::chrono::milliseconds timeout);
  void onTracks(const msg::TrackFrame& message);
  void onImage(const msg::Image& message);
  bool ownStream(const std::string& stream);
  std::vector<io::TrackedBox> rowsOf(const msg::TrackFrame& message);
  void drawFromSource(std::int64_t frame, const std::vector<io::TrackedBox>& rows);
  void join(std::int64_t frame);
  void draw(cv::Mat& image, std::int64_t frame, const std::vector<io::TrackedBox>& rows);

  LiveViewOptions options_;
  ViewOutput& output_;
  std::ostream& log_;
  app::RateLimitedLog warnings_;
  std::unique_ptr<detector::FrameSource> source_;
  std::int64_t next_source_frame_;  // the frame number of the source's next image
  TrackOverlay overlay_;
  dds::Participant participant_;
  std::unique_ptr<dds::Reader<msg::TrackFrame, msg::TrackFramePubSubType>> tracks_;
  std::unique_ptr<dds::Reader<msg::TrackerConfiguration, msg::TrackerConfigurationPubSubType>> configs_;
  std::unique_ptr<dds::Reader<msg::Image, msg::ImagePubSubType>> images_;
  std::map<std::uint64_t, ClassNames> tables_;  // by configuration fingerprint
  std::set<std::uint64_t> given_up_;            // fingerprints waited for in vain (bounded)
  std::map<std::int64_t, std::vector<io::TrackedBox>> pending_tracks_;
  std::map<std::int64_t, cv::Mat> pending_images_;
  std::int64_t last_drawn_ = -1;
  bool source_ended_ = false;
  Clock::time_point first_drawn_, last_drawn_at_;
  LiveViewSummary summary_;
  std::atomic<bool> stop_{false};
};

nlohmann::json toJson(const LiveViewSummary& summary);

}  // namespace cort::tools
