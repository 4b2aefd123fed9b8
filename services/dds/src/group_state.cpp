#include "cort/dds/group_state.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "cort/dds/convert.hpp"
#include "cort/dds/message_keys.hpp"
#include "cort/dds/qos.hpp"
#include "cort/geometry/box_check.hpp"
#include "message_fields.hpp"

namespace cort::dds {

namespace {

template <std::size_t N>
bool allFinite(const std::array<double, N>& a) {
  return std::all_of(a.begin(), a.end(), [](double v) { return std::isfinite(v); });
}

}  // namespace

msg::GroupState toGroupStateMessage(const GroupSnapshot& snapshot, const std::string& stream, std::uint32_t run,
                                    const std::string& group, std::uint64_t fingerprint) {
  msg::GroupState m;
  m.stream(stream);
  m.run(run);
  m.group(group);
  m.config_fingerprint(fingerprint);
  m.stepped(snapshot.stepped);
  m.last_frame(snapshot.last_frame);
  m.next_local_id(snapshot.next_local_id);
  m.tracks().reserve(snapshot.tracks.size());
  for (const TrackSnapshot& t : snapshot.tracks) {
    msg::TrackSnapshot& o = m.tracks().emplace_back();
    o.local_id(t.local_id);
    o.kalman_state(t.state);
    o.kalman_covariance(t.covariance);
    o.observed_state(t.observed_state);
    o.observed_covariance(t.observed_covariance);
    o.lifecycle(static_cast<msg::TrackState>(t.lifecycle));  // the same values, as convert.cpp relies on
    o.in_counter(t.in_counter);
    o.age(t.age);
    o.hits(t.hits);
    o.misses(t.misses);
    o.votes(t.votes);
    o.embedding_capacity(static_cast<std::uint32_t>(t.embedding_capacity));
    o.embedding_dimension(static_cast<std::uint32_t>(t.embedding_dimension));
    o.embedding_next(static_cast<std::uint32_t>(t.embedding_next));
    const std::size_t filled = static_cast<std::size_t>(t.embedding_size) * static_cast<std::size_t>(t.embedding_dimension);
    o.embeddings().assign(t.embeddings.begin(), t.embeddings.begin() + static_cast<std::ptrdiff_t>(filled));
    o.last_detection(toBoxMessage(t.last_detection));
    o.last_score(t.last_score);
  }
  return m;
}

void validate(const msg::GroupState& message) {
  const std::string group = nameProblem(message.group()).empty() ? message.group() : printable(message.group(), 32);
  const std::string prefix = topic::groupState(group) + " stream '" + printable(message.stream().to_string()) +
                             "' after frame " + std::to_string(message.last_frame()) + ": ";
  const auto refuse = [&](const std::string& what) { throw std::invalid_argument(prefix + what); };
  if (const std::string p = streamNameProblem(message.stream().to_string()); !p.empty()) refuse("stream " + p);
  if (message.group().empty()) refuse("group is empty");
  if (const std::string p = nameProblem(message.group()); !p.empty()) refuse("group " + p);
  const auto& tracks = message.tracks();
  checkSize(prefix, "tracks", tracks.size(), kMaxTracks);
  std::uint64_t previous = 0;
  std::size_t floats = 0;
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    const msg::TrackSnapshot& t = tracks[i];
    const auto at = [i] { return element("tracks", i); };  // (only for a refusal)
    if (t.local_id() <= previous || t.local_id() >= message.next_local_id())
      refuse(at() + ".local_id " + std::to_string(t.local_id()) + " is not ascending, or not below next_local_id " +
             std::to_string(message.next_local_id()));
    previous = t.local_id();
    if (t.lifecycle() != msg::TRACK_TENTATIVE && t.lifecycle() != msg::TRACK_EFFECTIVE)
      refuse(at() + ".lifecycle is neither tentative nor effective");
    if (!allFinite(t.kalman_state()) || !allFinite(t.kalman_covariance()) || !allFinite(t.observed_state()) ||
        !allFinite(t.observed_covariance()))
      refuse(at() + ": a filter value is not finite");
    if (t.votes().size() > kMaxClassNames)
      refuse(at() + ".votes has " + std::to_string(t.votes().size()) + " elements, more than the limit of " +
             std::to_string(kMaxClassNames));
    if (!std::all_of(t.votes().begin(), t.votes().end(), [](double v) { return std::isfinite(v); }))
      refuse(at() + ": a vote is not finite");
    const std::uint32_t capacity = t.embedding_capacity(), dimension = t.embedding_dimension();
    if (capacity > kMaxEmbeddingHistory)
      refuse(at() + ".embedding_capacity " + std::to_string(capacity) + " is above the limit of " +
             std::to_string(kMaxEmbeddingHistory));
    if (dimension > kMaxEmbeddingDimension)
      refuse(at() + ".embedding_dimension " + std::to_string(dimension) + " is above the limit of " +
             std::to_string(kMaxEmbeddingDimension));
    const std::size_t values = t.embeddings().size();
    const std::size_t rows = dimension == 0 ? 0 : values / dimension;
    if ((dimension == 0 && values != 0) || (dimension != 0 && values % dimension != 0) || rows > capacity)
      refuse(at() + ".embeddings: " + std::to_string(values) + " values are not whole rows of " +
             std::to_string(dimension) + ", at most " + std::to_string(capacity));
    if (t.embedding_next() >= std::max<std::uint32_t>(capacity, 1))
      refuse(at() + ".embedding_next " + std::to_string(t.embedding_next()) + " is not below the capacity " +
             std::to_string(capacity));
    floats += static_cast<std::size_t>(capacity) * dimension;
    if (floats > kMaxStateFloats)
      refuse("the appearance histories hold more than " + std::to_string(kMaxStateFloats) + " values");
    if (!std::all_of(t.embeddings().begin(), t.embeddings().end(), [](float v) { return std::isfinite(v); }))
      refuse(at() + ": an embedding value is not finite");
    if (!std::isfinite(t.last_score())) refuse(at() + ".last_score is not finite");
    const msg::BoundingBox& b = t.last_detection();
    if (const auto problem = findBoxProblem(toBox(b), kMaxBoxCoordinate)) refuse(problem->describe(at() + ".last_detection"));
  }
}

GroupSnapshot toGroupSnapshot(const msg::GroupState& message) {
  GroupSnapshot s;
  s.next_local_id = message.next_local_id();
  s.stepped = message.stepped();
  s.last_frame = message.last_frame();
  s.tracks.reserve(message.tracks().size());
  for (const msg::TrackSnapshot& t : message.tracks()) {
    TrackSnapshot& o = s.tracks.emplace_back();
    o.local_id = t.local_id();
    o.state = t.kalman_state();
    o.covariance = t.kalman_covariance();
    o.observed_state = t.observed_state();
    o.observed_covariance = t.observed_covariance();
    o.lifecycle = t.lifecycle() == msg::TRACK_EFFECTIVE ? TrackState::Effective : TrackState::Tentative;
    o.in_counter = t.in_counter();
    o.age = t.age();
    o.hits = t.hits();
    o.misses = t.misses();
    o.votes = t.votes();
    o.embedding_capacity = static_cast<int>(t.embedding_capacity());
    o.embedding_dimension = static_cast<int>(t.embedding_dimension());
    o.embedding_size = t.embedding_dimension() == 0 ? 0 : static_cast<int>(t.embeddings().size() / t.embedding_dimension());
    o.embedding_next = static_cast<int>(t.embedding_next());
    o.embeddings.assign(static_cast<std::size_t>(t.embedding_capacity()) * t.embedding_dimension(), 0.0f);
    std::copy(t.embeddings().begin(), t.embeddings().end(), o.embeddings.begin());
    o.last_detection = toBox(t.last_detection());
    o.last_score = t.last_score();
  }
  return s;
}

}  // namespace cort::dds
