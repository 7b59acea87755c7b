#include "config/profile_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "config/config_error.hpp"
#include "config/strict_yaml.hpp"

namespace cmracd::config {

namespace {

std::string too_large() {
  return "is larger than " + std::to_string(kMaxProfileBytes) + " bytes (1 MiB), the most a profile may have";
}

const char* file_kind(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// Closes the descriptor on every way out.
struct Fd {
  int fd;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

std::string read_profile_file(const std::string& file) {
  // O_NONBLOCK: opening a FIFO without a writer returns at once (and is
  // refused below) instead of waiting for one.
  const Fd f{::open(file.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY)};
  if (f.fd < 0)
    throw ConfigError(file, 0, "", std::string("cannot open the profile for reading: ") + std::strerror(errno));
  struct stat st {};
  if (::fstat(f.fd, &st) != 0)
    throw ConfigError(file, 0, "", std::string("cannot read the profile's status: ") + std::strerror(errno));
  if (!S_ISREG(st.st_mode))
    throw ConfigError(file, 0, "", std::string("is ") + file_kind(st.st_mode) + ": a profile must be a regular file");
  if (static_cast<unsigned long long>(st.st_size) > kMaxProfileBytes) throw ConfigError(file, 0, "", too_large());
  // Read to the bound and one byte past it: a file that grew since fstat is still caught.
  std::string text(kMaxProfileBytes + 1, '\0');
  std::size_t got = 0;
  while (got < text.size()) {
    const ssize_t n = ::read(f.fd, text.data() + got, text.size() - got);
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      throw ConfigError(file, 0, "", std::string("reading the profile failed: ") + std::strerror(errno));
    }
    got += static_cast<std::size_t>(n);
  }
  if (got > kMaxProfileBytes) throw ConfigError(file, 0, "", too_large());
  text.resize(got);
  return text;
}

}  // namespace cmracd::config
