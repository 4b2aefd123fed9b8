// The bounds of what comes in over DDS, without DDS traffic:
//  - GuardedType (cort/dds/guarded_type.hpp) refuses, without throwing, a payload whose key is
//    longer than the IDL's bound (which the generated type would truncate, and whose unbounded
//    getKey throws: the crash of issue 9), that does not deserialize (a bad boolean, cut short,
//    a sequence longer than the payload) or that holds a NUL inside a key; it reports each
//    refusal to the RefusalSink of its thread, leaves the empty sample, whose key it computes;
//    valid samples of every type round-trip unchanged;
//  - the refusal reports (1st, 2nd, 4th...), the key checks for writers, and the name bounds of
//    dds::validate.
// Payloads with over-long keys are written with tests/support's unbounded copy of the IDL.

#include "cort/dds/guarded_type.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <fastcdr/exceptions/BadParamException.h>
#include <fastcdr/exceptions/NotEnoughMemoryException.h>

#include "cort/dds/convert.hpp"
#include "cort/dds/message_keys.hpp"
#include "cort/dds/sample_refusal.hpp"
#include "cort/dds/tracker_configuration.hpp"
#include "cortPubSubTypes.h"
#include "cort_unboundedPubSubTypes.h"
#include "support/thrown_message.hpp"

namespace {

using Payload = eprosima::fastrtps::rtps::SerializedPayload_t;
using Handle = eprosima::fastrtps::rtps::InstanceHandle_t;
namespace msg = cort::msg;
namespace wide = cort_unbounded::msg;
template <class T>
using Guarded = cort::dds::GuardedType<T>;

template <class Type>
Payload serialized(typename Type::type sample) {
  Type type;
  Payload payload(type.getSerializedSizeProvider(&sample)());
  EXPECT_TRUE(type.serialize(&sample, &payload));
  return payload;
}

// Installs a RefusalSink on this thread for the scope.
struct Refusals {
  Refusals() : outer(std::exchange(cort::dds::detail::refusal_sink, &sink)) {}
  ~Refusals() { cort::dds::detail::refusal_sink = outer; }
  cort::dds::detail::RefusalSink sink;
  cort::dds::detail::RefusalSink* outer;
};

wide::DetectionFrame wideDetections(const std::string& stream) {
  wide::DetectionFrame m;
  m.stream(stream);
  m.frame(7);
  m.class_names({"Car", "Pedestrian"});
  wide::Detection d;
  d.class_id(1);
  d.score(0.5f);
  d.box().x2(10.0);
  d.box().y2(20.0);
  m.detections({d, d});
  return m;
}

Handle keyOf(msg::DetectionFrame sample) {
  Guarded<msg::DetectionFramePubSubType> type;
  Handle handle;
  EXPECT_TRUE(type.getKey(&sample, &handle, false));
  return handle;
}

TEST(GuardedType, RefusesAKeyLongerThanTheBoundWithoutThrowing) {
  const std::string stream(300, 'x');
  Payload payload = serialized<wide::DetectionFramePubSubType>(wideDetections(stream));

  // Why the guard: the unbounded type's getKey throws for a 300-byte key (in Fast DDS's receive
  // thread that ended the process), and the bounded type truncates it silently.
  wide::DetectionFrame unbounded = wideDetections(stream);
  wide::DetectionFramePubSubType unbounded_type;
  Handle handle;
  EXPECT_THROW(unbounded_type.getKey(&unbounded, &handle, false), eprosima::fastcdr::exception::NotEnoughMemoryException);
  msg::DetectionFrame truncated;
  msg::DetectionFramePubSubType plain;
  ASSERT_TRUE(plain.deserialize(&payload, &truncated));
  EXPECT_EQ(truncated.stream().size(), 80u);

  Guarded<msg::DetectionFramePubSubType> guarded;
  msg::DetectionFrame sample;
  sample.frame(99);
  Refusals refusals;
  bool accepted = true;
  EXPECT_NO_THROW(accepted = guarded.deserialize(&payload, &sample));
  EXPECT_FALSE(accepted);
  EXPECT_EQ(refusals.sink.count, 1u);
  EXPECT_NE(refusals.sink.reason.find("stream is 300 bytes, longer than its bound of 80"), std::string::npos)
      << refusals.sink.reason;
  EXPECT_NE(refusals.sink.reason.find("xxxxxxxx"), std::string::npos) << "the key's first bytes";
  EXPECT_LT(refusals.sink.reason.size(), 160u) << "not the whole key";
  // The sample is left empty, so Fast DDS's key computation puts the refused sample in the
  // instance of the empty key (no valid stream), where the take that refuses it again finds it.
  EXPECT_EQ(sample, msg::DetectionFrame());
  EXPECT_EQ(keyOf(sample), keyOf(msg::DetectionFrame()));
}

TEST(GuardedType, WithoutASinkItRefusesAlike) {
  Payload payload = serialized<wide::TrackFramePubSubType>([] {
    wide::TrackFrame m;
    m.stream(std::string(300, 't'));
    return m;
  }());
  Guarded<msg::TrackFramePubSubType> guarded;
  msg::TrackFrame sample;
  EXPECT_FALSE(guarded.deserialize(&payload, &sample));
  EXPECT_EQ(sample, msg::TrackFrame());
}

TEST(GuardedType, AcceptsTheBoundAndRefusesOneByteMore) {
  Guarded<msg::DetectionFramePubSubType> guarded;
  for (std::size_t length : {std::size_t{1}, std::size_t{79}, std::size_t{80}}) {
    Payload payload = serialized<wide::DetectionFramePubSubType>(wideDetections(std::string(length, 'a')));
    msg::DetectionFrame sample;
    Refusals refusals;
    EXPECT_TRUE(guarded.deserialize(&payload, &sample)) << length << ": " << refusals.sink.reason;
    EXPECT_EQ(sample.stream(), std::string(length, 'a'));
    EXPECT_EQ(sample.detections().size(), 2u);
    EXPECT_EQ(refusals.sink.count, 0u);
  }
  Payload payload = serialized<wide::DetectionFramePubSubType>(wideDetections(std::string(81, 'a')));
  msg::DetectionFrame sample;
  EXPECT_FALSE(guarded.deserialize(&payload, &sample));
}

TEST(GuardedType, RefusesAKeyWithANulInside) {
  // "abXcd" on the wire with the X made a NUL: the bounded type keeps the bytes before it, "ab",
  // another stream. (fastcdr writes a std::string up to its first NUL, so no writer sends this.)
  Payload payload = serialized<msg::EmbeddingFramePubSubType>([] {
    msg::EmbeddingFrame m;
    m.stream("abXcd");
    m.model("recorded");
    return m;
  }());
  unsigned char* x = std::find(payload.data, payload.data + payload.length, 'X');
  ASSERT_NE(x, payload.data + payload.length);
  *x = 0;
  Guarded<msg::EmbeddingFramePubSubType> guarded;
  msg::EmbeddingFrame sample;
  Refusals refusals;
  EXPECT_FALSE(guarded.deserialize(&payload, &sample));
  EXPECT_NE(refusals.sink.reason.find("NUL"), std::string::npos) << refusals.sink.reason;
}

// The offset of the first byte where two payloads differ.
std::size_t firstDifference(const Payload& a, const Payload& b) {
  std::size_t i = 0;
  while (i < a.length && i < b.length && a.data[i] == b.data[i]) ++i;
  return i;
}

TEST(GuardedType, RefusesWhatDoesNotDeserialize) {
  msg::TrackFrame m;
  m.stream("cam0");
  m.frame(3);
  Guarded<msg::TrackFramePubSubType> guarded;
  msg::TrackFrame sample;

  // A boolean other than 0 or 1: fastcdr throws, which the generated deserialize lets through.
  Payload no = serialized<msg::TrackFramePubSubType>(m);
  m.end_of_stream(true);
  Payload bad = serialized<msg::TrackFramePubSubType>(m);
  const std::size_t at = firstDifference(no, bad);
  ASSERT_LT(at, bad.length);
  bad.data[at] = 2;
  msg::TrackFramePubSubType plain;
  EXPECT_THROW(plain.deserialize(&bad, &sample), eprosima::fastcdr::exception::BadParamException);
  {
    Refusals refusals;
    EXPECT_FALSE(guarded.deserialize(&bad, &sample));
    EXPECT_NE(refusals.sink.reason.find("does not deserialize"), std::string::npos) << refusals.sink.reason;
  }
  // Cut short.
  Payload cut = serialized<msg::TrackFramePubSubType>(m);
  cut.length -= 5;
  EXPECT_FALSE(guarded.deserialize(&cut, &sample));
  // A sequence that claims 4 billion elements (the last member of an empty frame's payload).
  Payload huge = serialized<msg::TrackFramePubSubType>(m);
  std::memset(huge.data + huge.length - 4, 0xff, 4);
  EXPECT_FALSE(guarded.deserialize(&huge, &sample));
  // An encapsulation fastcdr does not read (XCDR2).
  Payload xcdr2 = serialized<msg::TrackFramePubSubType>(m);
  xcdr2.data[1] = 0x07;
  EXPECT_FALSE(guarded.deserialize(&xcdr2, &sample));
  // Fewer bytes than the encapsulation and the key's length.
  Payload tiny = serialized<msg::TrackFramePubSubType>(m);
  tiny.length = 3;
  EXPECT_FALSE(guarded.deserialize(&tiny, &sample));
}

// Deserializes what GuardedType serialized; fails the test on a refusal.
template <class Type>
typename Type::type roundTrip(const typename Type::type& sample) {
  Payload payload = serialized<Guarded<Type>>(sample);
  typename Type::type back;
  Refusals refusals;
  EXPECT_TRUE(Guarded<Type>().deserialize(&payload, &back)) << refusals.sink.reason;
  return back;
}

TEST(GuardedType, ValidSamplesOfEveryTypeRoundTrip) {
  // Strings of every length modulo 8 around the key, so that every alignment of the members
  // after them occurs.
  for (std::size_t n = 0; n < 9; ++n) {
    SCOPED_TRACE(n);
    const std::string key(1 + n, 'k'), name(n, 'n');
    msg::Detection d;
    d.class_id(2);
    d.score(0.25f);
    d.box().x1(1.5);
    d.box().y2(3.25);
    msg::Track t;
    t.id(9);
    t.box().x2(4.0);
    t.state(msg::TRACK_EFFECTIVE);
    t.reported(true);
    t.detection_index(-1);
    t.stage(msg::STAGE_APPEARANCE);

    msg::DetectionFrame detections;
    detections.stream(key);
    detections.frame(-5);
    detections.frame_rate(10.0f);
    detections.class_names({name, "Car", ""});
    detections.end_of_stream(n % 2 == 0);
    detections.detections(std::vector<msg::Detection>(n, d));
    EXPECT_EQ(roundTrip<msg::DetectionFramePubSubType>(detections), detections);

    msg::EmbeddingFrame embeddings;
    embeddings.stream(key);
    embeddings.model(name);
    embeddings.dimension(3);
    embeddings.values(std::vector<float>(3 * n, 0.5f));
    EXPECT_EQ(roundTrip<msg::EmbeddingFramePubSubType>(embeddings), embeddings);
    std::vector<std::int32_t> index(n);
    for (std::size_t k = 0; k < index.size(); ++k) index[k] = static_cast<std::int32_t>(2 * k);
    embeddings.detection_index(index);  // a lazy answer
    EXPECT_EQ(roundTrip<msg::EmbeddingFramePubSubType>(embeddings), embeddings);

    msg::EmbeddingRequest request;
    request.stream(key);
    request.frame(-5);
    request.detection_index(index);
    EXPECT_EQ(roundTrip<msg::EmbeddingRequestPubSubType>(request), request);

    msg::TrackFrame tracks;
    tracks.stream(std::string(80 - n, 's'));
    tracks.run(n);
    tracks.iou_only(true);
    tracks.tracks(std::vector<msg::Track>(n, t));
    EXPECT_EQ(roundTrip<msg::TrackFramePubSubType>(tracks), tracks);

    msg::GroupFrame group;
    group.stream(key);
    group.group(name);
    for (std::size_t k = 0; k < 2; ++k) {  // a batch of two frames
      msg::GroupFrameEntry& entry = group.frames().emplace_back();
      entry.frame(static_cast<std::int64_t>(k));
      entry.detections(std::vector<msg::Detection>(n, d));
      entry.detection_index(std::vector<std::int32_t>(n, 4));
      entry.dimension(2);
      entry.embeddings(std::vector<float>(2 * n, 1.0f));
    }
    EXPECT_EQ(roundTrip<msg::GroupFramePubSubType>(group), group);

    msg::GroupTracks answer;
    answer.stream(key);
    answer.group(name);
    for (std::size_t k = 0; k < 2; ++k) {
      msg::GroupTracksEntry& entry = answer.frames().emplace_back();
      entry.frame(static_cast<std::int64_t>(k));
      entry.tracks(std::vector<msg::Track>(n, t));
    }
    EXPECT_EQ(roundTrip<msg::GroupTracksPubSubType>(answer), answer);

    msg::TrackerConfiguration configuration;
    configuration.tracker(std::string(200 + n, 'h'));
    configuration.yaml(name + "\nkey: value\n");
    configuration.class_names({"Car", name});
    configuration.groups({name});
    configuration.output_dead_reckoned(true);
    EXPECT_EQ(roundTrip<msg::TrackerConfigurationPubSubType>(configuration), configuration);

    msg::SolverStatus status;
    status.solver_id(key + ":1:Car");
    status.group(name);
    status.host(name);
    status.active(true);
    EXPECT_EQ(roundTrip<msg::SolverStatusPubSubType>(status), status);

    msg::Image image;
    image.stream(key);
    image.encoding(name);
    image.data(std::vector<std::uint8_t>(n, 7));
    EXPECT_EQ(roundTrip<msg::ImagePubSubType>(image), image);
  }
}

TEST(SampleRefusals, AreReportedAtTheFirstSecondFourthEighth) {
  cort::dds::detail::SampleRefusalCounter counter;
  std::vector<std::uint64_t> reported;
  for (int i = 0; i < 20; ++i)
    if (auto r = counter.add(1, "why", "cort/tracks")) reported.push_back(r->count);
  EXPECT_EQ(reported, (std::vector<std::uint64_t>{1, 2, 4, 8, 16}));
  EXPECT_EQ(counter.count(), 20u);
  EXPECT_FALSE(counter.add(0, "none", "cort/tracks"));
  EXPECT_FALSE(counter.add(5, "25", "cort/tracks"));   // 21..25
  const auto r = counter.add(10, "35", "cort/tracks");  // passes 32
  ASSERT_TRUE(r);
  EXPECT_EQ(r->count, 35u);
  EXPECT_NE(r->message().find("cort/tracks: refused a sample: 35; 35 refused so far"), std::string::npos)
      << r->message();
}

TEST(MessageKeys, BoundsComeFromTheIdl) {
  EXPECT_EQ(cort::dds::kMaxStreamName, 80u);
  EXPECT_EQ(cort::dds::kMaxProcessKey, 255u);
  EXPECT_STREQ(cort::dds::MessageKey<msg::SolverStatus>::field, "solver_id");
  EXPECT_NO_THROW(cort::dds::checkStreamName(std::string(80, 'a')));
  EXPECT_NO_THROW(cort::dds::checkStreamName("Kamera-Stra\xc3\x9f" "e/3"));
  EXPECT_THROW(cort::dds::checkStreamName(std::string(81, 'a')), std::invalid_argument);
  EXPECT_THROW(cort::dds::checkStreamName(""), std::invalid_argument);
  EXPECT_THROW(cort::dds::checkStreamName("cam\n0"), std::invalid_argument);
  EXPECT_THROW(cort::dds::checkProcessKey(std::string(256, 'h'), "tracker"), std::invalid_argument);
  EXPECT_EQ(cort::dds::printable("a\nb"), "a\\x0ab");
  EXPECT_EQ(cort::dds::printable(std::string(60, 'z'), 4), "zzzz... (60 bytes)");
  // Writers refuse a stream name the bounded key would truncate.
  cort::Frame frame;
  EXPECT_THROW(cort::dds::toDetectionsMessage(frame, {std::string(81, 'c')}), std::invalid_argument);
  EXPECT_THROW(cort::dds::toEmbeddingsMessage(frame, std::string(81, 'c'), "m"), std::invalid_argument);
  EXPECT_THROW(cort::dds::toTracksMessage(cort::FrameResult{}, std::string(81, 'c'), 0, false, cort::OutputParams{}),
               std::invalid_argument);
}

// The validation error of `check`, or "" when it passes.
template <class F>
std::string errorOf(F check) {
  return cort::testing::thrownMessage<std::invalid_argument>(check);
}

TEST(ReceivedNames, AreBoundedBeforeUse) {
  msg::DetectionFrame d;
  d.stream("cam0");
  d.frame(4);
  EXPECT_EQ(errorOf([&] { cort::dds::validate(d); }), "");
  d.stream("cam\t0");
  EXPECT_EQ(errorOf([&] { cort::dds::validate(d); }),
            "cort/detections frame 4: stream holds a control character (byte 0x09 at 3)");
  d.stream("cam0");
  d.class_names(std::vector<std::string>(cort::dds::kMaxClassNames + 1, "Car"));
  EXPECT_EQ(errorOf([&] { cort::dds::validate(d); }),
            "cort/detections frame 4: class_names has 4097 elements, more than the limit of 4096");
  d.class_names({"Car", std::string(256, 'x')});
  EXPECT_EQ(errorOf([&] { cort::dds::validate(d); }),
            "cort/detections frame 4: class_names[1] is 256 bytes, longer than the limit of 255");

  msg::EmbeddingFrame e;
  e.stream("cam0");
  e.frame(4);
  e.model(std::string(300, 'm'));
  EXPECT_EQ(errorOf([&] { cort::dds::validate(e); }),
            "cort/embeddings frame 4: model is 300 bytes, longer than the limit of 255");

  msg::GroupFrame g;
  g.stream("cam0");
  g.frames().emplace_back().frame(2);
  g.group(std::string(1000, 'g'));
  const std::string group_error = errorOf([&] { cort::dds::validate(g); });
  EXPECT_NE(group_error.find("group is 1000 bytes, longer than the limit of 255"), std::string::npos) << group_error;
  EXPECT_LT(group_error.size(), 200u) << "the topic names the group in a few bytes";

  msg::SolverStatus s;
  s.solver_id("host:1:Car");
  s.group("Car");
  s.host(std::string("ho\x1bst"));
  EXPECT_EQ(errorOf([&] { cort::dds::validate(s); }),
            "cort/solver_status of solver host:1:Car: host holds a control character at 2");

  msg::TrackerConfiguration c;
  c.tracker("host:1");
  c.yaml(std::string(cort::dds::kMaxConfigurationYaml + 1, ' '));
  EXPECT_NE(errorOf([&] { cort::dds::validate(c); }).find("yaml is 1048577 bytes"), std::string::npos);
  c.yaml("");
  c.class_names({"Car", ""});
  EXPECT_EQ(errorOf([&] { cort::dds::validate(c); }),
            "cort/tracker_config of tracker 'host:1': class_names[1] is empty");
  c.class_names({"Car"});
  c.groups({std::string(256, 'G')});
  EXPECT_EQ(errorOf([&] { cort::dds::validate(c); }),
            "cort/tracker_config of tracker 'host:1': groups[0] is 256 bytes, longer than the limit of 255");
}

}  // namespace
