#include "daemon/operator/message_framing.hpp"

#include <cstring>

namespace cmracd::daemon::op {

MessageFramer::MessageFramer(std::size_t max_message_bytes) : max_message_bytes_(max_message_bytes) {}

void MessageFramer::append(std::string_view bytes) {
  if (overflowed_ || bytes.empty()) return;
  compact();
  buffer_.append(bytes.data(), bytes.size());
}

FrameStatus MessageFramer::next(std::string& out) {
  if (overflowed_) return FrameStatus::overflow;
  const std::size_t available = buffer_.size() - start_;
  // Only the bytes not yet scanned are searched: a message that arrives one
  // byte per read costs linear time, not quadratic.
  const char* base = buffer_.data() + start_;
  const void* nul = available > scanned_ ? std::memchr(base + scanned_, '\0', available - scanned_) : nullptr;
  if (nul == nullptr) {
    scanned_ = available;
    if (available > max_message_bytes_) {
      overflowed_ = true;
      buffer_.clear();
      start_ = scanned_ = 0;
      return FrameStatus::overflow;
    }
    return FrameStatus::need_more;
  }
  const std::size_t length = static_cast<std::size_t>(static_cast<const char*>(nul) - base);
  if (length > max_message_bytes_) {
    // The NUL came, but too late: treated like a message without one, so the
    // bound does not depend on how the bytes were split into reads.
    overflowed_ = true;
    buffer_.clear();
    start_ = scanned_ = 0;
    return FrameStatus::overflow;
  }
  out.assign(base, length);
  start_ += length + 1;
  scanned_ = 0;
  return FrameStatus::message;
}

void MessageFramer::compact() {
  // Drop what was handed out once it is most of the buffer: amortised O(1).
  if (start_ == 0) return;
  if (start_ == buffer_.size()) {
    buffer_.clear();
    start_ = 0;
  } else if (start_ > buffer_.size() / 2) {
    buffer_.erase(0, start_);
    start_ = 0;
  }
}

}  // namespace cmracd::daemon::op
