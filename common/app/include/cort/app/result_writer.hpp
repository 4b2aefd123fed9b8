#pragma once
// Tracker results as MOTChallenge or KITTI result files, one per sequence (cort-track) or stream
// (cort-record): the rows the tracker reports (isReported() under the configuration's `output`
// section, or the tracker's own choice as cort/tracks carries it in Track.reported), the counts
// every summary gives (frames, rows, distinct track ids), written once.
//
//   MOT    frame,id,x,y,w,h,score,-1,-1,-1
//   KITTI  frame id Type -1 -1 -10 x1 y1 x2 y2 -1 -1 -1 -1000 -1000 -1000 -10 score
//          (Type from the class table; a class id outside it is an error)

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "cort/app/reported_track_count.hpp"
#include "cort/tracker/class_names.hpp"
#include "cort/tracker/track_report.hpp"
#include "cort/tracker/tracker_config.hpp"

namespace cort::app {

enum class ResultFormat { Mot, Kitti };

ResultFormat parseResultFormat(const std::string& name);  // "mot" | "kitti"; else std::invalid_argument
const char* toString(ResultFormat format);

// Result file names. Names come from publishers (stream names) and from file names (sequences),
// so the file's name is an encoding E of the name: letters, digits, '-', '_' and '.' stay, every
// other byte (and a leading '.') becomes %XX, its value in two uppercase hex digits. E is
// injective (decoding %XX gives the name back: two names never share a file), and E(name) has
// no '/', no control character, no '+' and no leading '.' (no path leaves the folder, no file is
// hidden, and "S+2" is no name's first file). A name whose E is longer than kMaxEncodedName
// bytes is refused: with the longest run suffix, "+4294967296.txt" (15 bytes), every result
// file name then fits NAME_MAX (255). tools/cort-record/README.md documents it for streams.
inline constexpr std::size_t kMaxEncodedName = 240;

// The file of `name`'s run `index` (0-based) without ".txt": E(name), then "+<index + 1>" for
// index > 0 ("cam0", "cam0+2", "cam%2F1+3"). Throws std::invalid_argument naming the name when
// it is empty or E(name) is longer than kMaxEncodedName bytes.
std::string resultFileStem(const std::string& name, std::uint32_t index = 0);
// resultFileStem(name, index) + ".txt".
std::string resultFileName(const std::string& name, std::uint32_t index = 0);

// One sequence's or stream's file. Frames are written in the order given.
class ResultFile {
 public:
  // Creates the folder and truncates the file; throws std::runtime_error naming it on failure.
  ResultFile(std::filesystem::path path, ResultFormat format, ClassNames classes, const OutputParams& output);

  // One frame's tracks as the tracker reports them (FrameResult::tracks: every live track and
  // those deleted in the frame): writes those isReported() picks. Distinct ids are counted in
  // memory bounded by the live tracks (ReportedTrackCount), so a stream may run for days.
  void writeFrame(std::int64_t frame, const std::vector<TrackReport>& tracks);
  // The same with the rows chosen by the tracker (cort-record: Track.reported): tracks[i] is a
  // row when reported[i]; KITTI types come from `classes` (the tracker's published table) rather
  // than from the file's. Counted as writeFrame counts.
  void writeFrame(std::int64_t frame, const std::vector<TrackReport>& tracks, const std::vector<bool>& reported,
                  const ClassNames& classes);
  // Rows chosen already (OfflineTrackBuffer::take()): written as given. `distinct_tracks` is the
  // caller's count of distinct ids in its rows (OfflineTrackBuffer::reportedTracks(), which
  // forgets a track once it ended), so that the file holds no set of ids growing with the
  // sequence; tracks() counts the latest one given.
  void writeRows(std::int64_t frame, const std::vector<TrackReport>& rows, std::uint64_t distinct_tracks);
  // Hands what was written to the operating system (a SIGKILL then loses none of it); throws
  // std::runtime_error naming the file when writing failed.
  void flush();
  // Throws std::runtime_error naming the file when writing failed. Idempotent.
  void close();

  const std::string& path() const { return path_; }
  std::uint64_t frames() const { return frames_; }
  std::uint64_t rows() const { return rows_; }
  std::uint64_t tracks() const { return reported_.count() + chosen_tracks_; }  // distinct ids written

 private:
  void write(std::int64_t frame, const std::vector<TrackReport>& rows, const ClassNames& classes);

  std::string path_;
  ResultFormat format_;
  ClassNames classes_;
  OutputParams output_;
  std::ofstream out_;
  std::uint64_t frames_ = 0, rows_ = 0;
  ReportedTrackCount reported_;
  std::uint64_t chosen_tracks_ = 0;  // writeRows' distinct_tracks
  std::vector<TrackReport> chosen_;  // writeFrame's rows, reused
};

// The files of one folder, one per sequence or stream, opened on first use.
class ResultWriter {
 public:
  ResultWriter(std::filesystem::path folder, ResultFormat format, ClassNames classes, OutputParams output);

  // folder/resultFileName(name), or `path` when one is given (a single sequence written to -o FILE).
  // Throws as resultFileName and ResultFile's constructor.
  ResultFile& file(const std::string& name, const std::filesystem::path& path = {});
  // Throws std::invalid_argument when a track cannot be written: a class id outside the class
  // table in KITTI format. Checked before a message is accepted, so a bad one is skipped whole.
  void check(const std::vector<TrackReport>& tracks) const;
  // The same for the rows the tracker chose (tracks[i] when reported[i]) named with `classes`.
  void check(const std::vector<TrackReport>& tracks, const std::vector<bool>& reported,
             const ClassNames& classes) const;
  void close();  // every file; throws as ResultFile::close
  // Closes `name`'s file and forgets it, handing it back for its counts: a stream that ended
  // (cort-record), so that the writer holds only the open files however many streams come and
  // go. Throws as ResultFile::close; std::out_of_range when there is no such file.
  ResultFile release(const std::string& name);

  const std::map<std::string, ResultFile>& files() const { return files_; }

 private:
  std::filesystem::path folder_;
  ResultFormat format_;
  ClassNames classes_;
  OutputParams output_;
  std::map<std::string, ResultFile> files_;  // by name
};

}  // namespace cort::app
