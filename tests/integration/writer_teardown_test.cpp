// Deleting a RELIABLE writer whose matched reader never acknowledges returns.
//
// That is what cort-tracker does at exit after a cort-solver was killed: the dead solver's reader
// stays matched until its participant's lease expires (20 s by default) and never acknowledges,
// so the group-frames writer keeps sending its periodic heartbeat (every 5 ms). In Fast DDS 2.9.1,
// deleting such a writer could hang for good: RTPSWriter::deinit releases the history's samples
// one by one outside the writer's lock, and a heartbeat that fires in between walks a history
// whose released samples have sequence number 0 (StatefulWriter::add_gaps_for_holes_in_history_
// then counts up from 1 to 0, holding the lock the deleting thread waits for). Fast DDS fixed it
// in 2.10.3 (eProsima/Fast-DDS#4076); cort::dds::Writer clears the history before deleting the
// writer, which leaves that loop nothing to walk.
//
// The reader here is a cort-solver stopped with SIGSTOP: matched, alive as far as discovery
// knows, and silent. The test writes a full history for several streams (the longer the release
// loop, the likelier a heartbeat lands in it) and deletes the writer, many times over. A hang is
// reported by a watchdog (the test process then exits with a message) instead of ctest's timeout.
//
// DDS domain 199.

#include <signal.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "cort/dds/participant.hpp"
#include "cort/dds/qos.hpp"
#include "cort/dds/topic_io.hpp"
#include "cortPubSubTypes.h"
#include "integration/child_process.hpp"
#include "integration/dds_pipeline.hpp"
#include "integration/run_command.hpp"

namespace {

using namespace std::chrono_literals;
using GroupFramesWriter = cort::dds::Writer<cort::msg::GroupFrame, cort::msg::GroupFramePubSubType>;

// Fails the test process loudly if an iteration does not finish in time (a hang never does),
// after `on_hang` (which stops the child processes).
class Watchdog {
 public:
  Watchdog(std::chrono::seconds limit, std::function<void()> on_hang)
      : limit_(limit), on_hang_(std::move(on_hang)), thread_([this] { watch(); }) {}
  ~Watchdog() {
    done_ = true;
    thread_.join();
  }
  void progress(int iteration) {
    iteration_ = iteration;
    ++beats_;
  }

 private:
  void watch() {
    auto last_beats = beats_.load();
    auto since = std::chrono::steady_clock::now();
    while (!done_) {
      std::this_thread::sleep_for(50ms);
      if (beats_.load() != last_beats) {
        last_beats = beats_.load();
        since = std::chrono::steady_clock::now();
      } else if (std::chrono::steady_clock::now() - since > limit_) {
        std::fprintf(stderr, "WriterTeardown: deleting the writer of iteration %d never returned (hang)\n",
                     iteration_.load());
        std::fflush(stderr);
        on_hang_();
        std::_Exit(1);
      }
    }
  }
  std::chrono::seconds limit_;
  std::function<void()> on_hang_;
  std::atomic<bool> done_{false};
  std::atomic<int> iteration_{0};
  std::atomic<long> beats_{0};
  std::thread thread_;
};

TEST(WriterTeardown, AWriterWhoseReaderNeverAcknowledgesIsDeleted) {
  constexpr int kDomain = 199;
  constexpr int kIterations = 60;
  constexpr int kStreams = 8;  // x kGroupDepth samples in the history at deletion
  const cort::testing::ShmCleanup cleanup(kDomain);
  const auto dir = cort::testing::scratchDir("writer-teardown");
  cort::testing::ChildProcess solver(std::string(CORT_SOLVER_BIN) + " --group Car -c synthetic --domain " +
                                         std::to_string(kDomain),
                                     dir / "solver.log");
  cort::dds::Participant participant("writer_teardown_test", kDomain);
  {
    GroupFramesWriter first(participant, cort::dds::topic::groupFrames("Car"), cort::dds::groupQos());
    ASSERT_TRUE(first.waitForReaders(1, 30s)) << "cort-solver never matched\n" << solver.log();
  }
  solver.signal(SIGSTOP);  // matched and silent from now on
  Watchdog watchdog(60s, [&solver] { solver.signal(SIGKILL); });
  cort::msg::GroupFrame frame;
  frame.group("Car");
  frame.frames().resize(1);
  int deleted = 0;
  for (int i = 0; i < kIterations; ++i) {
    watchdog.progress(i);
    auto writer = std::make_unique<GroupFramesWriter>(participant, cort::dds::topic::groupFrames("Car"),
                                                      cort::dds::groupQos());
    // The writer matches the stopped reader from what discovery already knows of it.
    ASSERT_TRUE(writer->waitForReaders(1, 10s)) << "iteration " << i;
    for (int s = 0; s < kStreams; ++s) {
      frame.stream("cam" + std::to_string(s));
      for (int f = 0; f < cort::dds::kGroupDepth; ++f) {
        frame.frames()[0].frame(f);
        ASSERT_TRUE(writer->write(frame)) << "iteration " << i;
      }
    }
    writer.reset();  // the deletion that must return
    ++deleted;
  }
  EXPECT_EQ(deleted, kIterations);
  solver.signal(SIGCONT);
}

}  // namespace
