// The app layer's process conventions: runMain's exit statuses, the common options, --stats.

#include "cort/app/run_main.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cort/app/common_options.hpp"
#include "cort/app/stats_file.hpp"
#include "cort/app/version.hpp"
#include "integration/run_command.hpp"

namespace {

using cort::app::runMain;

int runWith(std::vector<std::string> args, const std::function<int()>& body, std::string* err = nullptr) {
  CLI::App app{"test tool", "cort-test"};
  cort::app::CommonOptions options;
  cort::app::addCommonOptions(app, options, cort::app::kDomain | cort::app::kQuiet);
  args.insert(args.begin(), "cort-test");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  ::testing::internal::CaptureStderr();
  ::testing::internal::CaptureStdout();
  const int code = runMain(app, static_cast<int>(argv.size()), argv.data(), body);
  const std::string out = ::testing::internal::GetCapturedStdout();
  const std::string e = ::testing::internal::GetCapturedStderr();
  if (err) *err = e + out;
  return code;
}

TEST(RunMain, ExitStatusesFollowTheConvention) {
  std::string err;
  EXPECT_EQ(runWith({}, [] { return 0; }), 0);
  EXPECT_EQ(runWith({}, [] { return 130; }), 130);  // a tool's own status passes through
  EXPECT_EQ(runWith({"--help"}, [] { return 1; }, &err), 0);
  EXPECT_NE(err.find("--domain"), std::string::npos) << err;
  EXPECT_EQ(runWith({"--version"}, [] { return 1; }, &err), 0);
  EXPECT_EQ(err, std::string("cort-test ") + cort::app::version() + "\n");
  EXPECT_EQ(runWith({"--no-such-option"}, [] { return 0; }), 2);
  EXPECT_EQ(runWith({"--domain", "300"}, [] { return 0; }), 2);  // checked while parsing
  EXPECT_EQ(runWith({}, []() -> int { throw cort::app::UsageError("--x and --y conflict"); }, &err), 2);
  EXPECT_NE(err.find("cort-test: error: --x and --y conflict"), std::string::npos) << err;
  EXPECT_EQ(runWith({}, []() -> int { throw std::runtime_error("in.txt:3: bad row"); }, &err), 1);
  EXPECT_EQ(err, "cort-test: error: in.txt:3: bad row\n");
}

TEST(RunMain, CheckOptionsMakesAnyErrorAUsageError) {
  EXPECT_THROW(cort::app::checkOptions([] { throw std::runtime_error("CORT_DOMAIN_ID=999"); }), cort::app::UsageError);
  EXPECT_NO_THROW(cort::app::checkOptions([] {}));
}

TEST(CommonOptions, OnlyTheChosenOptionsExist) {
  CLI::App app{"test tool", "cort-test"};
  cort::app::CommonOptions o;
  cort::app::addCommonOptions(app, o, cort::app::kTrackerConfig | cort::app::kStats);
  for (const char* name : {"--config", "--set", "--groups", "--mode", "--threads", "--print-config", "--stats",
                           "--version"})
    EXPECT_NO_THROW(app.get_option(name)) << name;
  for (const char* name : {"--domain", "--security", "--busy-poll", "--quiet"})
    EXPECT_THROW(app.get_option(name), CLI::OptionNotFound);
  app.parse("-c x.yaml --set a=1 --set b=2 -g g -t 2", /*program_name_included=*/false);
  EXPECT_EQ(o.config, "x.yaml");
  EXPECT_EQ(o.overrides, (std::vector<std::string>{"a=1", "b=2"}));
  EXPECT_EQ(o.groups, "g");
  EXPECT_EQ(o.threads, 2);
}

TEST(CommonOptions, SecurityTakesAProfileDirectory) {
  CLI::App app{"test tool", "cort-test"};
  cort::app::CommonOptions o;
  cort::app::addCommonOptions(app, o, cort::app::kDomain | cort::app::kSecurity);
  EXPECT_EQ(o.security, "") << "none given: cort_dds falls back to CORT_SECURITY";
  app.parse("--domain 7 --security /etc/cort/security/tracker", /*program_name_included=*/false);
  EXPECT_EQ(o.domain, 7);
  EXPECT_EQ(o.security, "/etc/cort/security/tracker");
}

TEST(StatsFile, WritesTheSummaryWithToolAndVersion) {
  const auto dir = cort::testing::scratchDir("stats-file");
  cort::app::StatsFile stats((dir / "s.json").string(), "cort-test");
  stats.write({{"frames", 12}, {"streams", {{"cam0", {{"rows", 3}}}}}});
  const auto j = nlohmann::json::parse(cort::testing::readFile(dir / "s.json"));
  EXPECT_EQ(j["tool"], "cort-test");
  EXPECT_EQ(j["version"], cort::app::version());
  EXPECT_EQ(j["frames"], 12);
  EXPECT_EQ(j["streams"]["cam0"]["rows"], 3);

  cort::app::StatsFile none("", "cort-test");  // no --stats: nothing happens
  EXPECT_NO_THROW(none.write({{"frames", 1}}));
  try {
    cort::app::StatsFile bad("/proc/nonexistent/s.json", "cort-test");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/proc/nonexistent/s.json"), std::string::npos) << e.what();
  }
}

}  // namespace
