// The streaming readers (cort/io/frame_streams.hpp, cort/app/sequence_stream.hpp) against the
// whole-file ones: the same frames, the same ParseError for every bad file, a clear UnsortedInput
// for rows out of frame order, and the whole-file fallback that keeps such files working.

#include <functional>
#include <optional>

#include "cort/app/sequence_source.hpp"
#include "cort/app/sequence_stream.hpp"
#include "cort/io/frame_streams.hpp"
#include "unit/io_test_support.hpp"

namespace cort::io {
namespace {

using namespace cort::io::testing;

ClassNames classes() { return ClassNames(std::vector<std::string>{"Car", "Pedestrian"}); }

std::string kittiRow(std::int64_t frame, const std::string& type, double x, double score) {
  char line[256];
  std::snprintf(line, sizeof line, "%lld -1 %s 0 0 -10 %.2f 10.00 %.2f 50.00 -1 -1 -1 -1000 -1000 -1000 -10 %.4f\n",
                static_cast<long long>(frame), type.c_str(), x, x + 20.0, score);
  return line;
}

std::vector<Frame> readAll(FrameStream stream) {
  std::vector<Frame> frames;
  Frame frame;
  while (stream.next(frame)) frames.push_back(frame);
  return frames;
}

::testing::AssertionResult sameFrames(const std::vector<Frame>& a, const std::vector<Frame>& b) {
  if (a.size() != b.size()) return ::testing::AssertionFailure() << a.size() << " frames vs " << b.size();
  for (std::size_t f = 0; f < a.size(); ++f) {
    const Frame &x = a[f], &y = b[f];
    if (x.number != y.number) return ::testing::AssertionFailure() << "frame " << f << ": number " << x.number << " vs " << y.number;
    if (x.detections.size() != y.detections.size())
      return ::testing::AssertionFailure() << "frame " << x.number << ": detection count";
    for (std::size_t d = 0; d < x.detections.size(); ++d) {
      const Detection &p = x.detections[d], &q = y.detections[d];
      if (p.class_id != q.class_id || !(p.box == q.box) || p.score != q.score)
        return ::testing::AssertionFailure() << "frame " << x.number << " detection " << d;
    }
    if (x.embeddings.rows() != y.embeddings.rows() || x.embeddings.cols() != y.embeddings.cols() ||
        x.embeddings != y.embeddings)
      return ::testing::AssertionFailure() << "frame " << x.number << ": embeddings";
  }
  return ::testing::AssertionSuccess();
}

// What `call` throws: "" when nothing, else the ParseError's message, marked when it is UnsortedInput.
std::string errorOf(const std::function<void()>& call) {
  try {
    call();
  } catch (const UnsortedInput& e) {
    return std::string("unsorted: ") + e.what();
  } catch (const ParseError& e) {
    return e.what();
  }
  return "";
}

TEST(FrameStreamTest, KittiFramesAreTheWholeFileReadersFrames) {
  TempDir dir;
  // BOM, CRLF, blank lines, DontCare-only frame, empty frames in between, no final newline.
  const std::string path = dir.write(
      "det.txt", "\xEF\xBB\xBF" + kittiRow(0, "Car", 1, 0.5) + "\r\n" + kittiRow(0, "pedestrian", 2, 0.25) +
                     kittiRow(3, "DontCare", 3, 1) + "   \n" + kittiRow(5, "Car", 4, 0.75) + kittiRow(5, "Car", 5, 0.5) +
                     "7 -1 Car 0 0 -10 1 2 3 4 -1 -1 -1 -1000 -1000 -1000 -10");
  EXPECT_TRUE(sameFrames(readAll(FrameStream::kitti(path, classes())), readKittiDetections(path, classes()).frames));
  EXPECT_TRUE(sameFrames(readAll(FrameStream::kitti(path, classes(), 12)),
                         readKittiDetections(path, classes(), 12).frames));  // padded
}

TEST(FrameStreamTest, LinesAcrossReadBlocks) {
  // About 5 MB: several 1 MB read blocks, lines cut at block ends.
  TempDir dir;
  std::mt19937 rng(3);
  std::string text;
  std::int64_t frame = 0;
  for (int row = 0; row < 50000; ++row) {
    frame += static_cast<std::int64_t>(rng() % 3 == 0 ? rng() % 4 : 0);
    text += kittiRow(frame, rng() % 2 ? "Car" : "Pedestrian", static_cast<double>(rng() % 1000), (rng() % 100) / 100.0);
  }
  const std::string path = dir.write("big.txt", text);
  const std::vector<Frame> streamed = readAll(FrameStream::kitti(path, classes()));
  EXPECT_TRUE(sameFrames(streamed, readKittiDetections(path, classes()).frames));
  EXPECT_EQ(streamed.back().number, frame);
}

TEST(FrameStreamTest, MotFramesAreTheWholeFileReadersFrames) {
  TempDir dir;
  const std::string path = dir.write("det.txt", "1,-1,1,2,3,4,0.5\n1,-1,5,6,7,8,-2,-1,-1,-1\n4,-1,1,1,1,1,9\n");
  EXPECT_TRUE(sameFrames(readAll(FrameStream::mot(path, 0)), readMotDetections(path, 0).frames));
  EXPECT_TRUE(sameFrames(readAll(FrameStream::mot(path, 0, 6)), readMotDetections(path, 0, 6).frames));
  EXPECT_TRUE(readAll(FrameStream::mot(dir.write("empty.txt", "\n\n"), 0, 0)).empty());
}

TEST(FrameStreamTest, BadRowsGiveTheWholeFileReadersErrors) {
  TempDir dir;
  const std::string good = kittiRow(0, "Car", 1, 0.5) + kittiRow(1, "Car", 1, 0.5);
  const std::vector<std::string> kitti_files = {
      good + kittiRow(2, "Truck", 1, 0.5),                                  // unknown class
      good + "2 -1 Car 0 0 -10 5 1 4 2 -1 -1 -1 -1000 -1000 -1000 -10\n",   // negative width
      good + "2 -1 Car 0 0\n",                                              // columns
      good + "x -1 Car 0 0 -10 1 2 3 4 -1 -1 -1 -1000 -1000 -1000 -10\n",   // frame
      good + kittiRow(-1, "Car", 1, 0.5),                                   // negative frame
      good + kittiRow(20000000, "Car", 1, 0.5),                             // beyond the maximum
      good + kittiRow(30, "Car", 1, 0.5),                                   // beyond num_frames (10)
      good + "2 -1 Car 0 0 -10 1 2 3 4 -1 -1 -1 -1000 -1000 -1000 ry 1\n",  // ignored column
  };
  for (std::size_t i = 0; i < kitti_files.size(); ++i) {
    const std::string path = dir.write("k" + std::to_string(i) + ".txt", kitti_files[i]);
    const std::string whole = errorOf([&] { readKittiDetections(path, classes(), 10); });
    ASSERT_FALSE(whole.empty()) << i;
    EXPECT_EQ(errorOf([&] { readAll(FrameStream::kitti(path, classes(), 10)); }), whole) << i;
  }
  const std::vector<std::string> mot_files = {"1,-1,1,2,3,4\n", "1,-1,1,2,3,4,0.5\n0,-1,1,2,3,4,1\n",
                                              "1,-1,1,2,-3,4,1\n", "1,-1,1,2,3,4,1e300\n", "1,-1,1,2,3,4,1,a\n"};
  for (std::size_t i = 0; i < mot_files.size(); ++i) {
    const std::string path = dir.write("m" + std::to_string(i) + ".txt", mot_files[i]);
    const std::string whole = errorOf([&] { readMotDetections(path, 0); });
    ASSERT_FALSE(whole.empty()) << i;
    EXPECT_EQ(errorOf([&] { readAll(FrameStream::mot(path, 0)); }), whole) << i;
  }
  EXPECT_EQ(errorOf([&] { FrameStream::kitti(dir.path("missing.txt"), classes()); }),
            errorOf([&] { readKittiDetections(dir.path("missing.txt"), classes()); }));
}

TEST(FrameStreamTest, RowsOutOfFrameOrderAreUnsortedInput) {
  TempDir dir;
  const std::string path = dir.write("det.txt", kittiRow(0, "Car", 1, 0.5) + kittiRow(3, "Car", 1, 0.5) +
                                                    kittiRow(2, "Car", 1, 0.5));
  EXPECT_EQ(errorOf([&] { readAll(FrameStream::kitti(path, classes())); }),
            "unsorted: " + path + ":3: frame 2 comes after frame 3: the file is not sorted by frame");
  EXPECT_EQ(readKittiDetections(path, classes()).frames.size(), 4u);  // legal for the whole-file reader
}

// ---- With embeddings, through app::SequenceStream ---------------------------------------------

std::vector<Frame> streamSequence(const app::SequenceInput& input, bool* streamed = nullptr) {
  app::SequenceStream stream(input, classes());
  if (streamed) *streamed = stream.streamed();
  std::vector<Frame> frames;
  for (const Frame* f = stream.next(); f != nullptr; f = stream.next()) frames.push_back(*f);
  EXPECT_EQ(frames.size(), stream.frameCount());
  return frames;
}

app::SequenceInput kittiInput(const std::string& path, const std::string& embeddings) {
  app::SequenceInput input;
  input.name = "seq";
  input.format = app::InputFormat::Kitti;
  input.path = path;
  input.embeddings = embeddings;
  return input;
}

TEST(SequenceStreamTest, EmbeddingsAreAttachedAsTheWholeFileReaderAttachesThem) {
  TempDir dir;
  const std::string det = dir.write("det.txt", kittiRow(0, "Car", 1, 0.5) + kittiRow(0, "Car", 9, 0.5) +
                                                   kittiRow(2, "Car", 4, 0.5) + kittiRow(3, "Car", 4, 0.5));
  // Frame 0 rows in any index order, frame 2 without embeddings (IoU-only), frame 3 covered.
  const std::string emb = dir.write("emb.csv", "0,1,0.5,1\n0,0,1,2\n3,0,7,8\n");
  const app::SequenceInput input = kittiInput(det, emb);
  bool streamed = false;
  const std::vector<Frame> frames = streamSequence(input, &streamed);
  EXPECT_TRUE(streamed);
  EXPECT_TRUE(sameFrames(frames, app::loadSequence(input, classes()).frames));
  EXPECT_EQ(frames[0].embeddings(1, 0), 0.5f);
  EXPECT_FALSE(frames[2].hasEmbeddings());
  // rewind() reads it all again (cort-track --repeat).
  app::SequenceStream stream(input, classes());
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<Frame> again;
    for (const Frame* f = stream.next(); f != nullptr; f = stream.next()) again.push_back(*f);
    EXPECT_TRUE(sameFrames(again, frames)) << pass;
    stream.rewind();
  }
}

TEST(SequenceStreamTest, RowsLongerThanAReadBlock) {
  // 30,000 values: a row of about 120 kB, longer than the 64 kB first read block.
  TempDir dir;
  const std::string det = dir.write("det.txt", kittiRow(0, "Car", 1, 0.5) + kittiRow(1, "Car", 2, 0.5));
  std::string row0 = "0,0", row1 = "1,0";
  for (int v = 0; v < 30000; ++v) {
    row0 += "," + std::to_string(v % 7) + ".5";
    row1 += ",-" + std::to_string(v % 5) + ".25";
  }
  const app::SequenceInput input = kittiInput(det, dir.write("emb.csv", row0 + "\n" + row1));
  const std::vector<Frame> frames = streamSequence(input);
  EXPECT_TRUE(sameFrames(frames, app::loadSequence(input, classes()).frames));
  ASSERT_EQ(frames[1].embeddings.cols(), 30000);
  EXPECT_EQ(frames[1].embeddings(0, 29999), -4.25f);
}

TEST(SequenceStreamTest, BadEmbeddingsGiveTheWholeFileReadersErrors) {
  TempDir dir;
  const std::string det = dir.write("det.txt", kittiRow(0, "Car", 1, 0.5) + kittiRow(0, "Car", 9, 0.5) +
                                                   kittiRow(1, "Car", 4, 0.5) + kittiRow(2, "Car", 4, 0.5));
  const std::vector<std::string> files = {
      "0,0,1,2\n1,0,1,2\n",                // frame 0 partly covered
      "0,0,1,2\n1,0,1,2\n2,0,x,1\n",       // ... but a bad value later wins, as in readEmbeddings
      "0,0,1,2\n0,1,1,2\n1,0,1\n",         // inconsistent dimension
      "0,0,1,2\n0,0,1,2\n",                // duplicate
      "0,2,1,2\n",                         // index out of range
      "0,0,1,2\n0,1,1,2\n5,0,1,2\n",       // frame not in the sequence (after the last)
      "-1,0,1,2\n",                        // frame not in the sequence (before the first)
      "0,0\n",                             // too few columns
      "0,0,1,2\n0,1,1,2\n2,0,1,2\n2,1,1,2\n",  // index out of range in the last frame
  };
  for (std::size_t i = 0; i < files.size(); ++i) {
    const app::SequenceInput input = kittiInput(det, dir.write("e" + std::to_string(i) + ".csv", files[i]));
    const std::string whole = errorOf([&] { app::loadSequence(input, classes()); });
    ASSERT_FALSE(whole.empty()) << i;
    EXPECT_EQ(errorOf([&] { streamSequence(input); }), whole) << i;
  }
  // A detection error comes before any embeddings error, as loadSequence reads detections first.
  const std::string bad_det = dir.write("bad.txt", kittiRow(0, "Car", 1, 0.5) + kittiRow(1, "Truck", 1, 0.5));
  const app::SequenceInput both = kittiInput(bad_det, dir.write("bad.csv", "0,5,1\n"));
  EXPECT_EQ(errorOf([&] { streamSequence(both); }), errorOf([&] { app::loadSequence(both, classes()); }));
}

TEST(SequenceStreamTest, UnsortedInputIsReadWholeWithTheSameFrames) {
  TempDir dir;
  const std::string sorted_det = dir.write("sorted.txt", kittiRow(0, "Car", 1, 0.5) + kittiRow(1, "Car", 2, 0.5) +
                                                             kittiRow(2, "Car", 3, 0.5));
  const std::string unsorted_det = dir.write("unsorted.txt", kittiRow(2, "Car", 3, 0.5) + kittiRow(0, "Car", 1, 0.5) +
                                                                 kittiRow(1, "Car", 2, 0.5));
  const std::string sorted_emb = dir.write("sorted.csv", "0,0,1\n1,0,2\n2,0,3\n");
  const std::string unsorted_emb = dir.write("unsorted.csv", "1,0,2\n0,0,1\n2,0,3\n");
  for (const auto& [det, emb, streams] : {std::tuple{sorted_det, sorted_emb, true}, std::tuple{unsorted_det, sorted_emb, false},
                                          std::tuple{sorted_det, unsorted_emb, false}}) {
    const app::SequenceInput input = kittiInput(det, emb);
    bool streamed = !streams;
    const std::vector<Frame> frames = streamSequence(input, &streamed);
    EXPECT_EQ(streamed, streams) << det << " " << emb;
    EXPECT_TRUE(sameFrames(frames, app::loadSequence(input, classes()).frames)) << det << " " << emb;
  }
}

}  // namespace
}  // namespace cort::io
