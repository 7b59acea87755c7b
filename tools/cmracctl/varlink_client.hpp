#pragma once
// cmracctl's end of the control socket: one AF_UNIX connection, calls as
// NUL-terminated JSON, replies read with a deadline so a stuck daemon
// cannot hang a script.
#include <chrono>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

namespace cmracd::ctl {

// Cannot connect, the connection broke, a reply did not come in time.
struct ClientError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class VarlinkClient {
 public:
  VarlinkClient() = default;
  ~VarlinkClient();
  VarlinkClient(const VarlinkClient&) = delete;
  VarlinkClient& operator=(const VarlinkClient&) = delete;

  // Throws ClientError naming the socket and the errno text.
  void connect(const std::string& path, std::chrono::milliseconds timeout);

  void send(const nlohmann::json& call);

  // The next reply (throws on timeout, end of stream or a reply that is not
  // a JSON object).
  nlohmann::json receive(std::chrono::milliseconds timeout);

  // send + receive of a call that is not streamed.
  nlohmann::json call(const std::string& method, const nlohmann::json& parameters,
                      std::chrono::milliseconds timeout);

  const std::string& path() const { return path_; }

 private:
  int fd_ = -1;
  std::string path_;
  std::string buffer_;
};

}  // namespace cmracd::ctl
