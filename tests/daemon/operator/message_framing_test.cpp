#include "daemon/operator/message_framing.hpp"

#include <gtest/gtest.h>

namespace cmracd::daemon::op {
namespace {

std::vector<std::string> drain(MessageFramer& f) {
  std::vector<std::string> out;
  std::string m;
  while (f.next(m) == FrameStatus::message) out.push_back(m);
  return out;
}

TEST(MessageFramer, SplitsOnNulWhateverTheReadBoundaries) {
  const std::string stream = std::string("{\"a\":1}") + '\0' + "{}" + '\0' + '\0' + "tail";
  // Whole, and one byte per read: the same messages, in order.
  for (const std::size_t chunk : {stream.size(), std::size_t{1}, std::size_t{3}}) {
    MessageFramer f(100);
    std::vector<std::string> got;
    for (std::size_t i = 0; i < stream.size(); i += chunk) {
      f.append(std::string_view(stream).substr(i, chunk));
      for (auto& m : drain(f)) got.push_back(m);
    }
    EXPECT_EQ(got, (std::vector<std::string>{"{\"a\":1}", "{}", ""})) << chunk;
    EXPECT_EQ(f.buffered_bytes(), 4u);  // "tail" waits for its NUL
    std::string m;
    EXPECT_EQ(f.next(m), FrameStatus::need_more);
  }
}

TEST(MessageFramer, AMessageOfExactlyTheBoundPassesOneByteMoreOverflows) {
  MessageFramer f(8);
  f.append(std::string(8, 'x') + '\0');
  std::string m;
  ASSERT_EQ(f.next(m), FrameStatus::message);
  EXPECT_EQ(m, std::string(8, 'x'));

  f.append(std::string(8, 'y'));
  EXPECT_EQ(f.next(m), FrameStatus::need_more);  // 8 bytes, no NUL yet: may still fit
  f.append("y");
  EXPECT_EQ(f.next(m), FrameStatus::overflow);
  EXPECT_TRUE(f.overflowed());
  f.append(std::string("{}") + '\0');  // ignored: the stream cannot be resynchronised
  EXPECT_EQ(f.next(m), FrameStatus::overflow);
  EXPECT_EQ(f.buffered_bytes(), 0u);
}

TEST(MessageFramer, ALateNulInTheSameReadStillOverflows) {
  MessageFramer f(4);
  f.append(std::string("123456") + '\0');
  std::string m;
  EXPECT_EQ(f.next(m), FrameStatus::overflow);
}

TEST(MessageFramer, ManyMessagesDoNotGrowTheBuffer) {
  MessageFramer f(64);
  std::string m;
  for (int i = 0; i < 10000; ++i) {
    f.append(std::string("{\"i\":") + std::to_string(i) + "}" + '\0' + "{\"par");
    ASSERT_EQ(f.next(m), FrameStatus::message);
    f.append(std::string("tial\":1}") + '\0');
    ASSERT_EQ(f.next(m), FrameStatus::message);
    ASSERT_EQ(m, "{\"partial\":1}");
  }
  EXPECT_EQ(f.buffered_bytes(), 0u);
}

}  // namespace
}  // namespace cmracd::daemon::op
