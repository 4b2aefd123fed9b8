#include "track_subscriber.hpp"

#include <chrono>
#include <iostream>
#include <stdexcept>

#include "cort/io/formats.hpp"
#include "cort_qos.hpp"

namespace cort::cyclone_peer {

namespace {

using Clock = std::chrono::steady_clock;

// Which tracks a result file holds: those the tracker marks `reported`, its output policy (the
// output_tentative and output_dead_reckoned of its cort/tracker_config) applied to this frame, the
// rule cort-track and cort-record apply. A consumer therefore needs no configuration of its own.
// A DELETED track is never reported: it appears once, in the frame it ends, after its last
// reported frame.
bool inResultFile(const cort_msg_Track& track) { return track.reported; }

// The fields a KITTI result row holds.
TrackReport toReport(const cort_msg_Track& t) {
  TrackReport r;
  r.id = t.id;
  r.class_id = t.class_id;
  r.box = {t.box.x1, t.box.y1, t.box.x2, t.box.y2};
  r.score = t.score;
  return r;
}

constexpr std::uint32_t kTakeBatch = 64;

}  // namespace

TrackSubscriber::TrackSubscriber(TrackSubscriberOptions options)
    : options_(std::move(options)),
      classes_(options_.classes),
      participant_(dds_create_participant(static_cast<dds_domainid_t>(options_.domain), nullptr, nullptr),
                   "cannot join DDS domain " + std::to_string(options_.domain)),
      topic_(dds_create_topic(participant_.handle(), &cort_msg_TrackFrame_desc, "cort/tracks", nullptr, nullptr),
             "cannot create topic cort/tracks"),
      reader_(dds_create_reader(participant_.handle(), topic_.handle(), tracksReaderQos().get(), nullptr),
              "cannot create a cort/tracks reader"),
      waitset_(dds_create_waitset(participant_.handle()), "cannot create a waitset") {
  // The waitset wakes on data (a read condition, owned by the reader) and on a writer matched or
  // gone (the reader's status condition).
  const dds_entity_t data = check(dds_create_readcondition(reader_.handle(), DDS_ANY_STATE), "cannot create a read condition");
  check(dds_waitset_attach(waitset_.handle(), data, data), "cannot attach the read condition");
  check(dds_set_status_mask(reader_.handle(), DDS_SUBSCRIPTION_MATCHED_STATUS), "cannot watch cort/tracks matches");
  check(dds_waitset_attach(waitset_.handle(), reader_.handle(), reader_.handle()), "cannot attach the reader");
  out_.open(options_.output, std::ios::binary);
  if (!out_) throw std::runtime_error(options_.output + ": cannot write the result file");
}

void TrackSubscriber::run() {
  void* samples[kTakeBatch] = {};
  dds_sample_info_t infos[kTakeBatch];
  auto last_arrival = Clock::now();
  bool recording = true;
  while (recording && !stop_) {
    check(dds_waitset_wait(waitset_.handle(), nullptr, 0, DDS_MSECS(100)), "waiting for cort/tracks");
    reportMatches();
    // Loaned samples (the buffer's pointers are null): Cyclone keeps the memory until returned.
    const dds_return_t n = check(dds_take(reader_.handle(), samples, infos, kTakeBatch, kTakeBatch), "reading cort/tracks");
    if (n == 0) {
      const double idle = std::chrono::duration<double>(Clock::now() - last_arrival).count();
      if (options_.idle_timeout_s > 0 && summary_.frames > 0 && idle >= options_.idle_timeout_s) break;
      continue;
    }
    last_arrival = Clock::now();
    try {
      for (dds_return_t i = 0; i < n && recording; ++i)
        if (infos[i].valid_data) recording = record(*static_cast<const cort_msg_TrackFrame*>(samples[i]));
    } catch (...) {
      dds_return_loan(reader_.handle(), samples, n);
      throw;
    }
    dds_return_loan(reader_.handle(), samples, n);
  }
  dds_sample_lost_status_t lost{};
  if (dds_get_sample_lost_status(reader_.handle(), &lost) == DDS_RETCODE_OK) summary_.lost = lost.total_count;
  out_.close();
  if (!out_) throw std::runtime_error(options_.output + ": write failed");
}

void TrackSubscriber::reportMatches() {
  // Reading the status also resets it, so the status condition stops waking the waitset.
  dds_subscription_matched_status_t matched{};
  check(dds_get_subscription_matched_status(reader_.handle(), &matched), "reading the cort/tracks match status");
  if (matched.current_count == matched_writers_) return;
  matched_writers_ = matched.current_count;
  // Once a writer is matched here, its samples are accepted from its first heartbeat on: a
  // script may start the tracker's input after this line (the tracker itself waits for the
  // match seen from its side, --wait-subscribers).
  std::cerr << "cort-cyclone-peer: " << matched_writers_ << " cort/tracks writer(s) matched" << std::endl;
}

bool TrackSubscriber::record(const cort_msg_TrackFrame& frame) {
  const std::string stream = frame.stream;
  if (!started_) {
    if (!options_.stream.empty() && stream != options_.stream) {
      ++summary_.other_stream_frames;
      return true;
    }
    started_ = true;
    summary_.stream = stream;
    run_ = frame.run;
  } else if (stream != summary_.stream) {
    ++summary_.other_stream_frames;
    return true;
  } else if (frame.run != run_) {
    std::cerr << "cort-cyclone-peer: " << stream << " restarted (run " << frame.run << " after run " << run_
              << "): the result file ends with run " << run_ << "\n";
    return false;
  } else if (frame.end_of_stream) {
    // The run's last message (numbered as its last frame): its tracks are all Deleted, no rows.
    summary_.end_of_stream = true;
    return false;
  } else if (frame.frame <= last_frame_) {
    std::cerr << "cort-cyclone-peer: warning: " << stream << " frame " << frame.frame << " after frame "
              << last_frame_ << ", ignored\n";
    return true;
  }
  last_frame_ = frame.frame;

  rows_.clear();
  for (std::uint32_t i = 0; i < frame.tracks._length; ++i) {
    const cort_msg_Track& track = frame.tracks._buffer[i];
    if (!inResultFile(track)) continue;
    if (track.class_id < 0 || static_cast<std::size_t>(track.class_id) >= classes_.size())
      throw std::runtime_error("cort/tracks stream " + stream + " frame " + std::to_string(frame.frame) + ": tracks[" +
                               std::to_string(i) + "].class_id " + std::to_string(track.class_id) +
                               " has no name in --classes (" + std::to_string(classes_.size()) + " names)");
    rows_.push_back(toReport(track));
  }
  io::writeKittiResults(out_, frame.frame, rows_, classes_);
  ++summary_.frames;
  summary_.rows += rows_.size();
  if (frame.end_of_stream) {
    summary_.end_of_stream = true;
    return false;
  }
  return options_.frames == 0 || summary_.frames < options_.frames;
}

}  // namespace cort::cyclone_peer
