// cort-view: draws tracks over the video they were made from: a box, the id and class, and a
// trail per identity; writes a Motion-JPEG video and PNG snapshots. Offline from a result file,
// or live from cort/tracks (LiveView). See --help.

#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cort/app/common_options.hpp"
#include "cort/app/option_checks.hpp"
#include "cort/app/run_main.hpp"
#include "cort/app/stats_file.hpp"
#include "cort/dds/participant.hpp"
#include "cort/dds/shutdown_signal.hpp"
#include "cort/detector/frame_source.hpp"
#include "cort/io/formats.hpp"
#include "live_view.hpp"
#include "track_overlay.hpp"
#include "view_output.hpp"

using namespace cort;

namespace {

constexpr const char* kDescription = R"(cort-view: draw tracks over their video, from a file or live.

Offline: cort-view FRAMES TRACKS. FRAMES is what the tracks were made from: a folder of images
(name order; a MOTChallenge img1/ folder) or a video file, read as cort-detector reads it.
TRACKS is a result or ground-truth file: KITTI tracking label_02 (frames from 0) or MOTChallenge
(frame,id,x,y,w,h,...; frames from 1), told apart by its commas unless --format says. Every
track is drawn in a colour of its id's own, with "ID class" and a trail through its last --trail
bottom-centres.

Live: cort-view --live [FRAMES]. Subscribes to cort/tracks (RELIABLE) and draws each frame's
tracks as they come: the tracks the tracker reports (Track.reported: the rows cort-record
writes), KITTI class names from the tracker's cort/tracker_config, so a live run draws what the
offline viewer draws from the recorded KITTI file. One stream is drawn: --stream, else the first
to arrive; other streams' messages are counted. The images are FRAMES' (the image of track frame
F is FRAMES' image F - --first-frame; images the tracks skip are drawn without tracks, as offline,
and counted), or without FRAMES those on cort/images (cort-detector --publish-images), joined
with the tracks by frame: each side waits for the other at most --max-pending frames, then the
oldest is dropped; every drop is counted. Ends on the stream's end_of_stream, after --frames N
frames, after --idle-timeout seconds without input (once some came), at the end of FRAMES, or on
SIGINT/SIGTERM (exit 130). --stats FILE: the summary as JSON (frames, rows, track_messages,
images, frames_without_tracks, dropped_images, dropped_tracks, invalid_tracks, invalid_images,
out_of_order, beyond_source, other_streams, unnamed_frames, dds_dropped, dds_lost, refused,
ended, fps).
Domain: --domain, else the CORT_DOMAIN_ID environment variable, else 0. Security: --security DIR,
else CORT_SECURITY.

Writes --output (a Motion-JPEG .avi at the source's frame rate, else --fps) and, with
--snapshots DIR, DIR/frame-NNNNNN.png for each frame of --snapshot-frames (numbered as in
TRACKS, or as the live tracks number frames). Exit status: 0 on success (also --help,
--version), 1 on a bad source or file or a DDS failure, 2 on bad options, 130 when interrupted.)";

// Offline: the rows of TRACKS drawn over every image of FRAMES.
nlohmann::json drawFile(const std::string& frames_source, const std::string& tracks_path, const std::string& format,
                        int trail, double fps, tools::ViewOutput::Options output_options) {
  bool mot = format == "mot";
  if (format == "auto") {
    std::FILE* f = std::fopen(tracks_path.c_str(), "r");
    if (f == nullptr) throw std::runtime_error(tracks_path + ": cannot read");
    char line[512] = {0};
    mot = std::fgets(line, sizeof line, f) != nullptr && std::string(line).find(',') != std::string::npos;
    std::fclose(f);
  }
  const std::vector<io::TrackedBox> rows = mot ? io::readMotTracks(tracks_path) : io::readKittiTracks(tracks_path);
  const std::int64_t first = mot ? 1 : 0;  // the number of the source's first image in TRACKS
  std::map<std::int64_t, std::vector<io::TrackedBox>> by_frame;
  for (const io::TrackedBox& r : rows) by_frame[r.frame].push_back(r);

  detector::FrameSource source(frames_source);
  tools::ViewOutput output(std::move(output_options), source.frameRate() > 0 ? source.frameRate() : (fps > 0 ? fps : 10.0));
  tools::TrackOverlay overlay(trail);
  cv::Mat image;
  std::int64_t number = 0;
  int reported = 0;
  while (source.read(image, number)) {
    const std::int64_t frame = number + first;
    const auto it = by_frame.find(frame);
    overlay.draw(image, frame, it == by_frame.end() ? std::vector<io::TrackedBox>{} : it->second);
    output.write(image, frame);
    const std::int64_t total = source.frameCount();
    const int tenth = total >= 100 ? static_cast<int>(output.written() * 10 / total) : 0;
    if (tenth > reported) {
      reported = tenth;
      std::cerr << "cort-view: " << output.written() << "/" << total << " frames\n";
    }
  }
  output.close();
  std::printf("drew %zu tracks over %lld frames%s\n", rows.size(), static_cast<long long>(output.written()),
              output.describe().c_str());
  return {{"frames", output.written()}, {"rows", rows.size()}, {"snapshots", output.snapshotsWritten()}};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{kDescription, "cort-view"};
  app.get_formatter()->column_width(34);
  app::CommonOptions common;
  std::string frames_source, tracks_path, format = "auto", snapshot_frames;
  tools::ViewOutput::Options output_options;
  tools::LiveViewOptions live_options;
  bool live = false;
  int trail = 30;
  double fps = 0.0;
  app.add_option("FRAMES", frames_source, "A folder of images or a video file (live: optional, else cort/images)");
  app.add_option("TRACKS", tracks_path, "A KITTI or MOT tracks file (offline)");
  app.add_option("--format", format, "TRACKS layout")->capture_default_str()->check(CLI::IsMember({"auto", "kitti", "mot"}));
  app.add_option("-o,--output", output_options.video, "The video to write (.avi, Motion-JPEG)");
  app.add_option("--snapshots", output_options.snapshots, "Folder for PNG snapshots");
  app.add_option("--snapshot-frames", snapshot_frames, "Frames to snapshot, e.g. 10,50,120 (TRACKS' numbering)");
  app.add_option("--trail", trail, "Past positions in each trail (0: none)")->capture_default_str()->check(CLI::Range(0, 10000));
  app.add_option("--fps", fps, "Frame rate of the video when the source has none (default 10)")->check(app::numberIn(0.1, 1000.0));
  app.add_flag("--live", live, "Draw the tracks on cort/tracks as they come (over FRAMES, else cort/images)");
  app.add_option("--stream", live_options.stream, "Live: the stream to draw (default: the first to arrive)");
  app.add_option("--first-frame", live_options.first_frame, "Live: the track frame number of FRAMES' first image")
      ->capture_default_str()->check(app::wholeNumber(1000000000));
  app.add_option("--frames", live_options.max_frames, "Live: exit after N frames drawn (0 = no limit)")
      ->capture_default_str()->check(app::wholeNumber());
  app.add_option("--idle-timeout", live_options.idle_timeout_s, "Live: exit S seconds after the last input, once some came (0 = never)")
      ->capture_default_str()->check(app::seconds());
  app.add_option("--max-pending", live_options.max_pending, "Live, cort/images: unjoined frames kept per side (the oldest then go, counted)")
      ->capture_default_str()->check(CLI::Range(1, 4096));
  app::addCommonOptions(app, common, app::kDomain | app::kSecurity | app::kQuiet | app::kStats);
  app.get_option("--quiet")->description("Live: no start-up line");

  return app::runMain(app, argc, argv, [&] {
    app::checkOptions([&] {
      if (output_options.video.empty() && output_options.snapshots.empty())
        throw std::invalid_argument("give --output, --snapshots, or both");
      if (!output_options.snapshots.empty() && snapshot_frames.empty())
        throw std::invalid_argument("--snapshots needs --snapshot-frames");
      output_options.snapshot_frames = tools::parseSnapshotFrames(snapshot_frames);
      if (live && !tracks_path.empty())
        throw std::invalid_argument("--live takes FRAMES at most: its tracks come from cort/tracks, not a file");
      if (!live && (frames_source.empty() || tracks_path.empty()))
        throw std::invalid_argument("give FRAMES and TRACKS, or --live");
      if (live) live_options.domain = cort::dds::resolveDomainId(common.domain);
    });
    app::StatsFile stats(common.stats_path, "cort-view");
    if (!live) {
      stats.write(drawFile(frames_source, tracks_path, format, trail, fps, std::move(output_options)));
      return 0;
    }
    live_options.security = common.security;
    live_options.trail = trail;
    live_options.progress = !common.quiet;
    cort::dds::installShutdownHandlers();
    std::unique_ptr<detector::FrameSource> source;
    if (!frames_source.empty()) source = std::make_unique<detector::FrameSource>(frames_source);
    const double rate = source && source->frameRate() > 0 ? source->frameRate() : (fps > 0 ? fps : 10.0);
    tools::ViewOutput output(std::move(output_options), rate);
    tools::LiveView view(std::move(live_options), std::move(source), output);
    view.run();
    const tools::LiveViewSummary& s = view.summary();
    std::printf("drew %llu boxes over %llu frames of stream '%s' (%.1f fps)%s; dropped %llu images, %llu track frames; "
                "%llu frames without tracks\n",
                static_cast<unsigned long long>(s.rows), static_cast<unsigned long long>(s.frames), s.stream.c_str(), s.fps,
                output.describe().c_str(), static_cast<unsigned long long>(s.dropped_images),
                static_cast<unsigned long long>(s.dropped_tracks), static_cast<unsigned long long>(s.frames_without_tracks));
    std::fflush(stdout);
    stats.write(tools::toJson(s));
    if (s.interrupted) {
      std::cerr << "cort-view: interrupted\n";
      return 130;
    }
    return 0;
  });
}
