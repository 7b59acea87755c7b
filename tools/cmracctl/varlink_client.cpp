#include "tools/cmracctl/varlink_client.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace cmracd::ctl {

namespace {

std::string errno_text(int e) { return std::strerror(e); }

}  // namespace

VarlinkClient::~VarlinkClient() {
  if (fd_ >= 0) close(fd_);
}

void VarlinkClient::connect(const std::string& path, std::chrono::milliseconds timeout) {
  path_ = path;
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (path.empty() || path.size() >= sizeof(addr.sun_path)) throw ClientError("socket path too long: " + path);
  std::memcpy(addr.sun_path, path.c_str(), path.size() + 1);
  fd_ = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw ClientError("cannot create a socket: " + errno_text(errno));
  // A UNIX-domain connect waits while the daemon's backlog is full; the
  // send timeout bounds that wait (and later sends).
  timeval tv{};
  tv.tv_sec = static_cast<time_t>(timeout.count() / 1000);
  tv.tv_usec = static_cast<suseconds_t>((timeout.count() % 1000) * 1000);
  setsockopt(fd_, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof(tv));
  if (::connect(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) != 0) {
    const int e = errno;
    const std::string why = e == EAGAIN ? "timed out (daemon busy)" : errno_text(e);
    throw ClientError("cannot connect to " + path + ": " + why);
  }
}

void VarlinkClient::send(const nlohmann::json& call) {
  std::string bytes = call.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  bytes.push_back('\0');
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t w = ::send(fd_, bytes.data() + done, bytes.size() - done, MSG_NOSIGNAL);
    if (w < 0) {
      if (errno == EINTR) continue;
      throw ClientError("cannot send to " + path_ + ": " + errno_text(errno));
    }
    done += static_cast<std::size_t>(w);
  }
}

nlohmann::json VarlinkClient::receive(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    const std::size_t nul = buffer_.find('\0');
    if (nul != std::string::npos) {
      nlohmann::json j = nlohmann::json::parse(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(nul), nullptr, false);
      buffer_.erase(0, nul + 1);
      if (j.is_discarded() || !j.is_object()) throw ClientError("the daemon on " + path_ + " sent a reply that is not a JSON object");
      return j;
    }
    const auto left = std::chrono::ceil<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0) throw ClientError("no reply from " + path_ + " within " + std::to_string(timeout.count()) + " ms");
    pollfd p{fd_, POLLIN, 0};
    const int n = poll(&p, 1, static_cast<int>(left));
    if (n < 0 && errno != EINTR) throw ClientError("cannot read from " + path_ + ": " + errno_text(errno));
    if (n <= 0) continue;
    char buf[16384];
    const ssize_t r = recv(fd_, buf, sizeof(buf), 0);
    if (r == 0) throw ClientError("the daemon closed the connection on " + path_);
    if (r < 0) {
      if (errno == EINTR || errno == EAGAIN) continue;
      throw ClientError("cannot read from " + path_ + ": " + errno_text(errno));
    }
    buffer_.append(buf, static_cast<std::size_t>(r));
  }
}

nlohmann::json VarlinkClient::call(const std::string& method, const nlohmann::json& parameters,
                                   std::chrono::milliseconds timeout) {
  send({{"method", method}, {"parameters", parameters}});
  return receive(timeout);
}

}  // namespace cmracd::ctl
