// cort-view: draws tracks over the video they were made from: a box, the id and class, and a
// trail per identity; writes a Motion-JPEG video and PNG snapshots. See --help.

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "cort/app/common_options.hpp"
#include "cort/app/option_checks.hpp"
#include "cort/app/run_main.hpp"
#include "cort/detector/frame_source.hpp"
#include "cort/io/formats.hpp"
#include "track_overlay.hpp"

using namespace cort;

namespace {

constexpr const char* kDescription = R"(cort-view: draw tracks over their video.

FRAMES is what the tracks were made from: a folder of images (name order; a MOTChallenge img1/
folder) or a video file, read as cort-detector reads it. TRACKS is a result or ground-truth file:
KITTI tracking label_02 (frames from 0) or MOTChallenge (frame,id,x,y,w,h,...; frames from 1),
told apart by its commas unless --format says. Every track is drawn in a colour of its id's own,
with "ID class" and a trail through its last --trail bottom-centres.

Writes --output (a Motion-JPEG .avi at the source's frame rate, else --fps) and, with
--snapshots DIR, DIR/frame-NNNNNN.png for each frame of --snapshot-frames (numbered as in
TRACKS). Exit status: 0 on success (also --help, --version), 1 on a bad source or file, 2 on bad
options.)";

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{kDescription, "cort-view"};
  app::addVersionFlag(app);
  std::string frames_source, tracks_path, format = "auto", output, snapshots, snapshot_frames;
  int trail = 30;
  double fps = 0.0;
  app.add_option("FRAMES", frames_source, "A folder of images or a video file")->required();
  app.add_option("TRACKS", tracks_path, "A KITTI or MOT tracks file")->required();
  app.add_option("--format", format, "TRACKS layout")->capture_default_str()->check(CLI::IsMember({"auto", "kitti", "mot"}));
  app.add_option("-o,--output", output, "The video to write (.avi, Motion-JPEG)");
  app.add_option("--snapshots", snapshots, "Folder for PNG snapshots");
  app.add_option("--snapshot-frames", snapshot_frames, "Frames to snapshot, e.g. 10,50,120 (TRACKS' numbering)");
  app.add_option("--trail", trail, "Past positions in each trail (0: none)")->capture_default_str()->check(CLI::Range(0, 10000));
  app.add_option("--fps", fps, "Frame rate of the video when the source has none (default 10)")->check(app::numberIn(0.1, 1000.0));

  return app::runMain(app, argc, argv, [&] {
    std::map<std::int64_t, bool> wanted;
    app::checkOptions([&] {
      if (output.empty() && snapshots.empty()) throw std::invalid_argument("give --output, --snapshots, or both");
      if (!snapshots.empty() && snapshot_frames.empty()) throw std::invalid_argument("--snapshots needs --snapshot-frames");
      for (const std::string& item : app::splitList(snapshot_frames)) {
        std::size_t used = 0;
        long long f = -1;
        try {
          f = std::stoll(item, &used);
        } catch (const std::exception&) {
        }
        if (used != item.size() || f < 0) throw std::invalid_argument("--snapshot-frames: '" + item + "' is not a frame number");
        wanted[f] = true;
      }
    });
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
    const double rate = source.frameRate() > 0 ? source.frameRate() : (fps > 0 ? fps : 10.0);
    if (!snapshots.empty()) std::filesystem::create_directories(snapshots);
    cv::VideoWriter video;
    tools::TrackOverlay overlay(trail);
    cv::Mat image;
    std::int64_t number = 0, written = 0;
    int reported = 0;
    while (source.read(image, number)) {
      const std::int64_t frame = number + first;
      const auto it = by_frame.find(frame);
      overlay.draw(image, frame, it == by_frame.end() ? std::vector<io::TrackedBox>{} : it->second);
      if (!output.empty()) {
        if (!video.isOpened() &&
            !video.open(output, cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), rate, image.size()))
          throw std::runtime_error(output + ": cannot write the video");
        video.write(image);
      }
      if (wanted.count(frame)) {
        char name[32];
        std::snprintf(name, sizeof name, "frame-%06lld.png", static_cast<long long>(frame));
        const std::string path = (std::filesystem::path(snapshots) / name).string();
        if (!cv::imwrite(path, image)) throw std::runtime_error(path + ": cannot write the snapshot");
      }
      ++written;
      const std::int64_t total = source.frameCount();
      const int tenth = total >= 100 ? static_cast<int>(written * 10 / total) : 0;
      if (tenth > reported) {
        reported = tenth;
        std::cerr << "cort-view: " << written << "/" << total << " frames\n";
      }
    }
    video.release();
    std::printf("drew %zu tracks over %lld frames%s%s\n", rows.size(), static_cast<long long>(written),
                output.empty() ? "" : (" into " + output).c_str(), snapshots.empty() ? "" : (", snapshots in " + snapshots).c_str());
    return 0;
  });
}
