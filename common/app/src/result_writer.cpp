#include "cort/app/result_writer.hpp"

#include <cctype>
#include <stdexcept>
#include <utility>

#include "cort/io/formats.hpp"
#include "cort/tracker/tracker.hpp"

namespace fs = std::filesystem;

namespace cort::app {

ResultFormat parseResultFormat(const std::string& name) {
  if (name == "mot") return ResultFormat::Mot;
  if (name == "kitti") return ResultFormat::Kitti;
  throw std::invalid_argument("result format must be mot or kitti (got '" + name + "')");
}

const char* toString(ResultFormat format) { return format == ResultFormat::Mot ? "mot" : "kitti"; }

std::string resultFileStem(const std::string& name, std::uint32_t index) {
  if (name.empty()) throw std::invalid_argument("an empty name has no result file");
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::string out;
  out.reserve(name.size());
  for (std::size_t i = 0; i < name.size(); ++i) {
    const auto byte = static_cast<unsigned char>(name[i]);
    const bool kept = std::isalnum(byte) != 0 || byte == '-' || byte == '_' || (byte == '.' && i > 0);
    if (kept && byte < 0x80) {  // isalnum is ASCII-only in the C locale; say so for any locale
      out += static_cast<char>(byte);
    } else {
      out += '%';
      out += kHex[byte >> 4];
      out += kHex[byte & 0xF];
    }
  }
  if (out.size() > kMaxEncodedName) {
    std::string shown = name.substr(0, 32);
    for (char& c : shown)
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
    throw std::invalid_argument("'" + shown + (name.size() > 32 ? "...'" : "'") + " (" + std::to_string(name.size()) +
                                " bytes) makes a " + std::to_string(out.size()) +
                                "-byte file name, longer than the limit of " + std::to_string(kMaxEncodedName));
  }
  if (index > 0) out += "+" + std::to_string(std::uint64_t{index} + 1);
  return out;
}

std::string resultFileName(const std::string& name, std::uint32_t index) {
  return resultFileStem(name, index) + ".txt";
}

ResultFile::ResultFile(fs::path path, ResultFormat format, ClassNames classes, const OutputParams& output)
    : path_(path.string()), format_(format), classes_(std::move(classes)), output_(output) {
  if (path.has_parent_path()) fs::create_directories(path.parent_path());
  out_.open(path, std::ios::binary);
  if (!out_) throw std::runtime_error(path_ + ": cannot write result file");
}

void ResultFile::writeFrame(std::int64_t frame, const std::vector<TrackReport>& tracks) {
  chosen_.clear();
  for (const TrackReport& t : tracks) {
    const bool row = isReported(t, output_);
    reported_.add(t, row);
    if (row) chosen_.push_back(t);
  }
  write(frame, chosen_, classes_);
}

void ResultFile::writeFrame(std::int64_t frame, const std::vector<TrackReport>& tracks, const std::vector<bool>& reported,
                            const ClassNames& classes) {
  chosen_.clear();
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    reported_.add(tracks[i], reported[i]);
    if (reported[i] && tracks[i].state != TrackState::Deleted) chosen_.push_back(tracks[i]);
  }
  write(frame, chosen_, classes);
}

void ResultFile::writeRows(std::int64_t frame, const std::vector<TrackReport>& rows, std::uint64_t distinct_tracks) {
  chosen_tracks_ = distinct_tracks;
  write(frame, rows, classes_);
}

void ResultFile::write(std::int64_t frame, const std::vector<TrackReport>& rows, const ClassNames& classes) {
  if (format_ == ResultFormat::Mot) {
    io::writeMotResults(out_, frame, rows);
  } else {
    io::writeKittiResults(out_, frame, rows, classes);
  }
  ++frames_;
  rows_ += rows.size();
}

void ResultFile::flush() {
  out_.flush();
  if (!out_) throw std::runtime_error(path_ + ": write failed");
}

void ResultFile::close() {
  if (!out_.is_open()) return;  // closed already
  out_.close();
  if (!out_) throw std::runtime_error(path_ + ": write failed");
}

ResultWriter::ResultWriter(fs::path folder, ResultFormat format, ClassNames classes, OutputParams output)
    : folder_(std::move(folder)), format_(format), classes_(std::move(classes)), output_(output) {}

ResultFile& ResultWriter::file(const std::string& name, const fs::path& path) {
  auto it = files_.find(name);
  if (it == files_.end()) {
    it = files_.try_emplace(name, path.empty() ? folder_ / resultFileName(name) : path, format_, classes_, output_).first;
  }
  return it->second;
}

void ResultWriter::check(const std::vector<TrackReport>& tracks) const {
  check(tracks, std::vector<bool>(tracks.size(), true), classes_);
}

void ResultWriter::check(const std::vector<TrackReport>& tracks, const std::vector<bool>& reported,
                         const ClassNames& classes) const {
  if (format_ != ResultFormat::Kitti) return;
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    const TrackReport& t = tracks[i];
    if (reported[i] && (t.class_id < 0 || static_cast<std::size_t>(t.class_id) >= classes.size()))
      throw std::invalid_argument("class id " + std::to_string(t.class_id) + " is not in the configuration");
  }
}

void ResultWriter::close() {
  for (auto& [name, f] : files_) f.close();
}

ResultFile ResultWriter::release(const std::string& name) {
  const auto it = files_.find(name);
  if (it == files_.end()) throw std::out_of_range("no result file '" + name + "'");
  ResultFile file = std::move(it->second);
  files_.erase(it);
  file.close();
  return file;
}

}  // namespace cort::app
