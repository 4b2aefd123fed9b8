#include "cort/app/result_writer.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cort/app/output_file.hpp"
#include "cort/app/stats_file.hpp"
#include "cort/io/formats.hpp"
#include "cort/tracker/tracker.hpp"
#include "integration/run_command.hpp"

namespace {

namespace fs = std::filesystem;
using cort::ClassNames;
using cort::OutputParams;
using cort::TrackReport;
using cort::TrackState;
using cort::app::ResultFile;
using cort::app::ResultFormat;
using cort::app::ResultWriter;
using cort::testing::readFile;

TrackReport report(std::uint64_t id, TrackState state, std::uint32_t misses = 0, cort::ClassId class_id = 0) {
  TrackReport r;
  r.id = id;
  r.class_id = class_id;
  r.state = state;
  r.misses = misses;
  r.box = cort::Box::fromXywh(10.0 * static_cast<double>(id), 20, 30, 40);
  r.score = 0.5f;
  return r;
}

const ClassNames& classes() {
  static const ClassNames c({"Car", "Pedestrian"});
  return c;
}

// Three frames: track 1 confirmed from frame 1 and dead-reckoning in 2, track 2 tentative then
// deleted, track 3 effective in frame 2.
std::vector<std::vector<TrackReport>> frames() {
  return {{report(1, TrackState::Tentative), report(2, TrackState::Tentative)},
          {report(1, TrackState::Effective), report(2, TrackState::Deleted)},
          {report(1, TrackState::Effective, 1), report(3, TrackState::Effective, 0, 1)}};
}

TEST(ResultFile, WritesTheReportedTracksInTheChosenFormatAndCountsThem) {
  const fs::path dir = cort::testing::scratchDir("result-file");
  for (const ResultFormat format : {ResultFormat::Kitti, ResultFormat::Mot}) {
    SCOPED_TRACE(cort::app::toString(format));
    const OutputParams output;  // effective and matched only
    ResultFile file(dir / "sub" / "seq.txt", format, classes(), output);
    std::ostringstream expected;
    const auto all = frames();
    for (std::size_t f = 0; f < all.size(); ++f) {
      file.writeFrame(static_cast<std::int64_t>(f), all[f]);
      std::vector<TrackReport> rows;
      for (const auto& t : all[f])
        if (cort::isReported(t, output)) rows.push_back(t);
      if (format == ResultFormat::Kitti) {
        cort::io::writeKittiResults(expected, static_cast<std::int64_t>(f), rows, classes());
      } else {
        cort::io::writeMotResults(expected, static_cast<std::int64_t>(f), rows);
      }
    }
    file.close();
    file.close();  // idempotent
    EXPECT_EQ(readFile(dir / "sub" / "seq.txt"), expected.str());
    EXPECT_EQ(file.frames(), 3u);
    EXPECT_EQ(file.rows(), 2u);    // 1 in frame 1, 3 in frame 2 (1 dead-reckons: not reported)
    EXPECT_EQ(file.tracks(), 2u);  // ids 1 and 3
  }
}

TEST(ResultFile, TheOutputSectionChoosesTheRows) {
  const fs::path dir = cort::testing::scratchDir("result-file-output");
  OutputParams output;
  output.tentative = true;
  output.dead_reckoned = true;
  ResultFile file(dir / "seq.txt", ResultFormat::Mot, classes(), output);
  const auto all = frames();
  for (std::size_t f = 0; f < all.size(); ++f) file.writeFrame(static_cast<std::int64_t>(f), all[f]);
  file.close();
  EXPECT_EQ(file.rows(), 5u);  // everything but the Deleted report
  EXPECT_EQ(file.tracks(), 3u);
}

TEST(ResultFile, ChosenRowsAreWrittenAsGiven) {
  const fs::path dir = cort::testing::scratchDir("result-file-rows");
  ResultFile file(dir / "seq.txt", ResultFormat::Mot, classes(), OutputParams{});
  // Offline rows may be tentative (backfilled): written anyway.
  file.writeRows(0, {report(7, TrackState::Tentative)}, 1);
  file.writeRows(1, {report(7, TrackState::Tentative), report(8, TrackState::Effective)}, 2);
  file.close();
  std::ostringstream expected;
  cort::io::writeMotResults(expected, 0, {report(7, TrackState::Tentative)});
  cort::io::writeMotResults(expected, 1, {report(7, TrackState::Tentative), report(8, TrackState::Effective)});
  EXPECT_EQ(readFile(dir / "seq.txt"), expected.str());
  EXPECT_EQ(file.rows(), 3u);
  EXPECT_EQ(file.tracks(), 2u);
}

TEST(ResultFile, AnUnwritablePathIsAnErrorNamingIt) {
  try {
    ResultFile file("/proc/nonexistent/seq.txt", ResultFormat::Mot, classes(), OutputParams{});
    FAIL() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("/proc/nonexistent"), std::string::npos) << e.what();
  }
}

// A full disk shows only when the stream is flushed: close() says so, naming the file, so
// cort-track and cort-record exit 1 instead of leaving a short file behind.
TEST(ResultFile, AFullDeviceIsAnErrorAtCloseNamingTheFile) {
  ResultFile file("/dev/full", ResultFormat::Mot, classes(), OutputParams{});
  file.writeFrame(1, {report(1, TrackState::Effective)});
  try {
    file.close();
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "/dev/full: write failed");
  }
}

TEST(OutputFile, AFullDeviceIsAnErrorNamingTheFile) {
  EXPECT_NO_THROW(cort::app::writeFile(fs::temp_directory_path() / "cort_output_file_test.txt",
                                       [](std::ostream& out) { out << "text\n"; }));
  fs::remove(fs::temp_directory_path() / "cort_output_file_test.txt");
  try {
    cort::app::writeFile("/dev/full", [](std::ostream& out) { out << "a short text that sits in the buffer\n"; });
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "/dev/full: cannot write");
  }
  try {
    cort::app::writeFile("/proc/nonexistent/x.json", [](std::ostream&) {});
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "/proc/nonexistent/x.json: cannot create the file");
  }
}

TEST(StatsFile, AFullDeviceIsAnErrorNamingTheFile) {
  cort::app::StatsFile stats("/dev/full", "result_writer_test");
  try {
    stats.write(nlohmann::json{{"frames", 1}});
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "/dev/full: cannot write the --stats file");
  }
}

TEST(ResultWriter, OneFilePerNameWithSafeFileNames) {
  EXPECT_EQ(cort::app::resultFileName("0000"), "0000.txt");
  EXPECT_EQ(cort::app::resultFileName("TUD-Campus"), "TUD-Campus.txt");
  EXPECT_EQ(cort::app::resultFileName("MOT17-02-FRCNN"), "MOT17-02-FRCNN.txt");
  EXPECT_EQ(cort::app::resultFileName("site/cam 1"), "site%2Fcam%201.txt");

  const fs::path dir = cort::testing::scratchDir("result-writer");
  ResultWriter writer(dir, ResultFormat::Kitti, classes(), OutputParams{});
  ResultFile& a = writer.file("cam/0");
  EXPECT_EQ(&writer.file("cam/0"), &a);  // opened once
  writer.file("cam1").writeFrame(0, {report(1, TrackState::Effective)});
  ResultFile& single = writer.file("one", dir / "elsewhere.txt");
  EXPECT_EQ(single.path(), (dir / "elsewhere.txt").string());
  writer.close();
  EXPECT_TRUE(fs::exists(dir / "cam%2F0.txt"));
  EXPECT_EQ(writer.files().size(), 3u);
  EXPECT_EQ(writer.files().at("cam1").rows(), 1u);
}

// E(name), the injective encoding of names in file names (result_writer.hpp), decoded back.
std::string decode(const std::string& stem) {
  std::string name;
  for (std::size_t i = 0; i < stem.size(); ++i) {
    if (stem[i] != '%') {
      name += stem[i];
      continue;
    }
    EXPECT_LE(i + 2, stem.size() - 1) << stem;
    name += static_cast<char>(std::stoi(stem.substr(i + 1, 2), nullptr, 16));
    i += 2;
  }
  return name;
}

// What a file name must never hold, whatever the name.
void expectSafe(const std::string& file, const std::string& name) {
  SCOPED_TRACE("name of " + std::to_string(name.size()) + " bytes: " + file);
  EXPECT_LE(file.size(), 255u);  // NAME_MAX
  EXPECT_NE(file.front(), '.');  // not hidden, not "." or ".."
  for (char c : file) {
    EXPECT_NE(c, '/');
    EXPECT_NE(c, '\0');
    EXPECT_GE(static_cast<unsigned char>(c), 0x20);
    EXPECT_LT(static_cast<unsigned char>(c), 0x7f);
  }
}

TEST(ResultFileName, KeepsPlainNamesAndEscapesEveryOtherByte) {
  using cort::app::resultFileName;
  using cort::app::resultFileStem;
  EXPECT_EQ(resultFileName("cam0"), "cam0.txt");
  EXPECT_EQ(resultFileName("a.b_c-D9"), "a.b_c-D9.txt");
  EXPECT_EQ(resultFileName("../etc/passwd"), "%2E.%2Fetc%2Fpasswd.txt");
  EXPECT_EQ(resultFileName(".."), "%2E..txt");
  EXPECT_EQ(resultFileName("."), "%2E.txt");
  EXPECT_EQ(resultFileName("a%b"), "a%25b.txt");
  EXPECT_EQ(resultFileName("a+2"), "a%2B2.txt");
  EXPECT_EQ(resultFileName(std::string("tab\there\n")), "tab%09here%0A.txt");
  EXPECT_EQ(resultFileName("Stra\xc3\x9f" "e"), "Stra%C3%9Fe.txt");
  // Later runs: "+<n>", which no name's first file has (E escapes '+').
  EXPECT_EQ(resultFileName("a", 1), "a+2.txt");
  EXPECT_EQ(resultFileStem("a", 2), "a+3");
  EXPECT_NE(resultFileName("a", 1), resultFileName("a+2"));
  EXPECT_EQ(resultFileStem("a", 0xffffffffu), "a+4294967296");
  EXPECT_THROW(resultFileName(""), std::invalid_argument);
}

TEST(ResultFileName, IsInjectiveAndSafe) {
  using cort::app::resultFileStem;
  // Every name of up to two bytes, and longer ones mixing plain and escaped bytes.
  std::set<std::string> names;
  for (int a = 0; a < 256; ++a) {
    names.emplace(1, static_cast<char>(a));
    for (int b = 0; b < 256; ++b) names.insert(std::string{static_cast<char>(a), static_cast<char>(b)});
  }
  for (const char* n : {"a%2Fb", "a/b", "a%252Fb", "%25", "x+2", "x%2B2", "..a", ".%2E", "%2E."}) names.emplace(n);
  std::map<std::string, std::string> seen;  // file name -> name
  for (const std::string& name : names) {
    const std::string stem = resultFileStem(name);
    EXPECT_EQ(decode(stem), name) << stem;
    const auto [it, inserted] = seen.emplace(stem, name);
    EXPECT_TRUE(inserted) << "'" << name << "' and '" << it->second << "' share " << stem;
    EXPECT_EQ(stem.find('+'), std::string::npos) << stem;
    expectSafe(cort::app::resultFileName(name, 0xffffffffu), name);
  }
}

TEST(ResultFileName, EveryStreamNameTheIdlAllowsFitsAndLongerOnesAreRefused) {
  using cort::app::resultFileName;
  // 80 bytes (the IDL's bound on stream names), each escaped: 240, and the longest run suffix.
  const std::string worst(80, '\x01');
  EXPECT_EQ(cort::app::resultFileStem(worst).size(), cort::app::kMaxEncodedName);
  EXPECT_EQ(resultFileName(worst, 0xffffffffu).size(), 255u);
  expectSafe(resultFileName(worst, 0xffffffffu), worst);
  EXPECT_EQ(resultFileName(std::string(240, 'a')).size(), 244u);
  for (const std::string& name : {std::string(241, 'a'), std::string(81, '/'), std::string(300, 'x')}) {
    try {
      (void)resultFileName(name);
      FAIL() << name.size() << " bytes accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("longer than the limit of 240"), std::string::npos) << e.what();
      EXPECT_LT(std::string(e.what()).size(), 200u) << "the name is shown shortened";
    }
  }
}

TEST(ResultWriter, KittiNeedsEveryClassInTheTable) {
  const fs::path dir = cort::testing::scratchDir("result-writer-check");
  const ResultWriter kitti(dir, ResultFormat::Kitti, classes(), OutputParams{});
  EXPECT_NO_THROW(kitti.check({report(1, TrackState::Effective, 0, 1)}));
  EXPECT_THROW(kitti.check({report(1, TrackState::Effective, 0, 2)}), std::invalid_argument);
  EXPECT_THROW(kitti.check({report(1, TrackState::Effective, 0, -1)}), std::invalid_argument);
  const ResultWriter mot(dir, ResultFormat::Mot, classes(), OutputParams{});
  EXPECT_NO_THROW(mot.check({report(1, TrackState::Effective, 0, 9)}));  // MOT rows name no class

  EXPECT_EQ(cort::app::parseResultFormat("mot"), ResultFormat::Mot);
  EXPECT_EQ(cort::app::parseResultFormat("kitti"), ResultFormat::Kitti);
  EXPECT_THROW(cort::app::parseResultFormat("csv"), std::invalid_argument);
}

}  // namespace
