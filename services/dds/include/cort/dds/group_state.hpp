#pragma once
// cort/group/<group>/state on the wire: a class group's track state (cort::GroupSnapshot) as a
// msg::GroupState, and back. A remote solver publishes it every few frames so that the tracker
// can go on from it when the solver is lost, and the tracker sends its own with the frame that
// hands a group back (GroupFrame.resume): cort::FailoverSolver, Recovery::On.
//
// Every GroupState that arrives is validated before anything is allocated from its sizes: it
// may come from a buggy or hostile peer. Whether its tracks suit the group (votes per class and
// so on) is then ClassSolver::restore's check.

#include <cstddef>
#include <cstdint>
#include <string>

#include "cort.h"
#include "cort/tracker/group_snapshot.hpp"

namespace cort::dds {

// A track's appearance history holds at most this many rows (the configuration's h is far
// below), and a state at most kMaxStateFloats embedding values in all (64 MiB): what a peer can
// make the tracker allocate for one state.
inline constexpr std::uint32_t kMaxEmbeddingHistory = 1024;
inline constexpr std::size_t kMaxStateFloats = std::size_t{1} << 24;

// `snapshot` of `stream`'s run `run` of `group`, made with configuration `fingerprint`. Only the
// filled rows of each appearance history are carried.
msg::GroupState toGroupStateMessage(const GroupSnapshot& snapshot, const std::string& stream, std::uint32_t run,
                                    const std::string& group, std::uint64_t fingerprint);

// Throws std::invalid_argument naming cort/group/<group>/state, the stream, the track and the
// field: a stream or group that is not one, more than kMaxTracks tracks, local ids not
// ascending or not below next_local_id, a lifecycle other than tentative or effective, a
// non-finite filter value, vote, embedding value or score, more than kMaxClassNames votes, an
// appearance history past kMaxEmbeddingHistory rows or kMaxEmbeddingDimension values a row,
// embeddings not a whole number of rows (at most the capacity), next past the capacity, more
// than kMaxStateFloats embedding values in all, or a last detection box the core's rule refuses.
void validate(const msg::GroupState& message);

// A validated message as a GroupSnapshot (the appearance histories padded with zeros to their
// capacity, as ClassSolver::snapshot makes them).
GroupSnapshot toGroupSnapshot(const msg::GroupState& message);

}  // namespace cort::dds
