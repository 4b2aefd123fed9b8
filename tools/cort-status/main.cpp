// cort-status: the health of every CORT process on a domain, live like top (cort/health).
// The table and its checks are HealthTable's (health_table.hpp), fed by HealthMonitor
// (health_monitor.hpp); main parses, waits and prints.

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cort-status/health_monitor.hpp"
#include "cort/app/common_options.hpp"
#include "cort/app/option_checks.hpp"
#include "cort/app/run_main.hpp"
#include "cort/dds/participant.hpp"
#include "cort/dds/qos.hpp"
#include "cort/dds/shutdown_signal.hpp"

using namespace cort;

namespace {

constexpr const char* kDescription = R"(cort-status: the health of the CORT processes on a DDS domain, live.

Subscribes to cort/health (cort::msg::Health: RELIABLE, VOLATILE, KEEP_LAST 1 per process,
AUTOMATIC liveliness with a 2 s lease), which cort-tracker, cort-solver, cort-replay,
cort-record, cort-detector and cort-reid publish every --health-period seconds (default 1), and
prints one row per process, refreshed every --period seconds, like top:

  PROGRAM  PROCESS (<host>:<pid>:<program>)  STATE  AGE (since its last sample arrived)
  FRAMES  FRAMES/S (between its last two samples)  DROPPED  LOST  INVALID  P50_US  P99_US

STATE is starting, running or stopping as the process says; stopped once it stopped cleanly
(it said stopping and unregistered); gone when its liveliness was lost (killed, frozen, its
host unreachable), it unregistered without saying so, or no sample came for 3 of its periods.
Gone and stopped rows are forgotten after 60 s. FRAMES, DROPPED, LOST and INVALID count since
the process started (docs/operating.md, "Reading health", says what each program counts);
P50_US and P99_US are its own time per frame over its last period.

Every sample is checked before it is shown (names, states, NaN, infinite or negative figures,
frames going back): a refused one is counted and the last reason shown under the table. At most
--max-processes processes are held; a new one beyond replaces the longest-gone row, or is
refused when all are live.

--once waits --wait seconds for the processes to be discovered and to publish, prints one
table and exits (for scripts and tests); --json prints JSON instead (one object per refresh,
one line each): {"processes": [{"program", "process", "host", "state", "age_s", "uptime_s",
"frames", "frames_per_s", "dropped", "lost", "invalid", "latency_frames", "latency_p50_us",
"latency_p99_us"}, ...], "refused", "last_refusal", "max_processes"}.

Domain: --domain, else the CORT_DOMAIN_ID environment variable, else 0.
Security: --security DIR, else the CORT_SECURITY environment variable.
Stops on SIGINT/SIGTERM. Exit status: 0 on success (also --help, --version), 1 on a DDS failure,
2 on bad command-line options.)";

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{kDescription, "cort-status"};
  app.get_formatter()->column_width(34);
  app::CommonOptions common;
  app::addCommonOptions(app, common, app::kDomain | app::kSecurity);
  bool once = false, json = false;
  double period = 1.0, wait = 3.0;
  std::size_t max_processes = static_cast<std::size_t>(dds::kMaxHealthProcesses);
  app.add_flag("--once", once, "Print one table after --wait seconds and exit");
  app.add_flag("--json", json, "Print JSON (one object per line) instead of the table");
  app.add_option("--period", period, "Seconds between refreshes")->type_name("S")->capture_default_str()->check(app::positiveNumber(3600.0));
  app.add_option("--wait", wait, "--once: seconds to wait for processes before printing")
      ->type_name("S")->capture_default_str()->check(app::seconds());
  app.add_option("--max-processes", max_processes, "Processes held and shown at most")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t{1}, static_cast<std::size_t>(dds::kMaxHealthProcesses)));

  return app::runMain(app, argc, argv, [&] {
    app::checkOptions([&] { common.domain = dds::resolveDomainId(common.domain); });
    dds::installShutdownHandlers();
    dds::Participant participant("cort-status", common.domain, common.security);
    status::HealthMonitor monitor(participant, max_processes);
    const bool terminal = !json && ::isatty(STDOUT_FILENO) == 1;
    const auto print = [&] {
      const auto now = status::Clock::now();
      if (json) {
        // Names come from peers: invalid UTF-8 is replaced, never thrown.
        std::cout << monitor.json(now).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << std::endl;
      } else {
        if (terminal) std::cout << "\x1b[H\x1b[2J";  // top-like: redraw in place
        std::cout << "cort-status: domain " << participant.domainId() << "\n" << monitor.text(now) << std::flush;
        if (!terminal) std::cout << "\n";
      }
    };
    const auto sleepUntil = [&](status::Clock::time_point until) {
      while (!dds::shutdownRequested() && status::Clock::now() < until)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    };
    if (once) {
      sleepUntil(status::Clock::now() + std::chrono::duration_cast<status::Clock::duration>(std::chrono::duration<double>(wait)));
      print();
      return 0;
    }
    const auto step = std::chrono::duration_cast<status::Clock::duration>(std::chrono::duration<double>(period));
    auto next = status::Clock::now() + step;
    while (!dds::shutdownRequested()) {
      sleepUntil(next);
      if (dds::shutdownRequested()) break;
      print();
      next += step;
    }
    return 0;
  });
}
