#pragma once
// One connection's incoming bytes cut into varlink messages: JSON objects
// each terminated by a NUL byte. The buffer is bounded so a client that never
// sends a NUL cannot make the daemon grow without limit; once a message is
// longer than the bound the stream cannot be re-synchronised (the next NUL
// may be anywhere) and the connection must be closed.
#include <cstddef>
#include <string>
#include <string_view>

namespace cmracd::daemon::op {

enum class FrameStatus {
  message,    // `out` holds one complete message (without its NUL)
  need_more,  // no complete message buffered yet
  overflow,   // a message exceeded the bound: close the connection
};

class MessageFramer {
 public:
  static constexpr std::size_t kDefaultMaxMessageBytes = 64 * 1024;

  explicit MessageFramer(std::size_t max_message_bytes = kDefaultMaxMessageBytes);

  // Appends bytes as received. Ignored once overflowed.
  void append(std::string_view bytes);

  // The next complete message, in order.
  FrameStatus next(std::string& out);

  bool overflowed() const { return overflowed_; }
  std::size_t buffered_bytes() const { return buffer_.size() - start_; }

 private:
  void compact();

  std::size_t max_message_bytes_;
  std::string buffer_;
  std::size_t start_ = 0;    // first byte not yet handed out
  std::size_t scanned_ = 0;  // bytes from start_ known to hold no NUL
  bool overflowed_ = false;
};

}  // namespace cmracd::daemon::op
