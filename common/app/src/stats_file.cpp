#include "cort/app/stats_file.hpp"

#include <stdexcept>

#include <nlohmann/json.hpp>

#include "cort/app/version.hpp"

namespace cort::app {

StatsFile::StatsFile(const std::string& path, std::string tool) : path_(path), tool_(std::move(tool)) {
  if (path_.empty()) return;
  out_.open(path_, std::ios::binary | std::ios::trunc);
  if (!out_) throw std::runtime_error(path_ + ": cannot write the --stats file");
}

void StatsFile::write(const nlohmann::json& summary) {
  if (path_.empty()) return;
  nlohmann::json j = summary;
  j["tool"] = tool_;
  j["version"] = version();
  out_ << j.dump(2) << "\n";
  out_.close();
  if (!out_) throw std::runtime_error(path_ + ": cannot write the --stats file");
}

}  // namespace cort::app
