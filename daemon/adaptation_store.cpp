#include "daemon/adaptation_store.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>

#include <nlohmann/json.hpp>

namespace cmracd::daemon {

namespace {

using nlohmann::json;

// A file larger than this is not a saved adaptation (a few hundred values at most).
constexpr std::size_t kMaxFileBytes = 4u << 20;

std::string errno_text(int e) { return std::string(std::strerror(e)); }

std::string hex64(std::uint64_t v) {
  char b[17];
  std::snprintf(b, sizeof b, "%016" PRIx64, v);
  return b;
}

bool parse_hex64(const std::string& s, std::uint64_t& v) {
  if (s.size() != 16) return false;
  v = 0;
  for (char c : s) {
    int d = 0;
    if (c >= '0' && c <= '9') d = c - '0';
    else if (c >= 'a' && c <= 'f') d = c - 'a' + 10;
    else if (c >= 'A' && c <= 'F') d = c - 'A' + 10;
    else return false;
    v = (v << 4) | static_cast<std::uint64_t>(d);
  }
  return true;
}

std::string directory_of(const std::string& path) {
  const std::string d = std::filesystem::path(path).parent_path().string();
  return d.empty() ? std::string(".") : d;
}

// write(2) until all of it is out (EINTR and short writes retried).
bool write_all(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    if (n == 0) {
      errno = EIO;
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  return true;
}

std::string failed(const std::string& path, const char* step, int e) {
  return "adaptation file " + path + ": " + step + " failed: " + errno_text(e);
}

std::string write_file_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    const int e = errno;
    return failed(tmp, "open", e);
  }
  const char* step = nullptr;
  if (!write_all(fd, text)) step = "write";
  else if (::fsync(fd) != 0) step = "fsync";
  int e = step != nullptr ? errno : 0;  // before close() can change it
  if (::close(fd) != 0 && step == nullptr) {
    step = "close";
    e = errno;
  }
  if (step != nullptr) {
    ::unlink(tmp.c_str());
    return failed(tmp, step, e);
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    e = errno;
    ::unlink(tmp.c_str());
    return failed(path, "rename from .tmp", e);
  }
  // The rename is durable only once the directory entry is.
  const std::string dir = directory_of(path);
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd < 0) {
    e = errno;
    return failed(path, ("open of the directory " + dir).c_str(), e);
  }
  if (::fsync(dfd) != 0) {
    e = errno;
    ::close(dfd);
    return failed(path, ("fsync of the directory " + dir).c_str(), e);
  }
  if (::close(dfd) != 0) {
    e = errno;
    return failed(path, ("close of the directory " + dir).c_str(), e);
  }
  return {};
}

AdaptationLoad ignored(const std::string& path, const std::string& why) {
  AdaptationLoad r;
  r.status = AdaptationStatus::ignored;
  r.message = "adaptation file " + path + " ignored: " + why;
  return r;
}

// The file's bytes, or an error text; `absent` set when it does not exist.
bool read_file(const std::string& path, std::string& text, bool& absent, std::string& error) {
  absent = false;
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    const int e = errno;
    absent = e == ENOENT;
    error = "open failed: " + errno_text(e);
    return false;
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    error = S_ISDIR(st.st_mode) ? "is a directory, not a file" : "is not a regular file";
    ::close(fd);
    return false;
  }
  char buf[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int e = errno;
      error = "read failed: " + errno_text(e);
      ::close(fd);
      return false;
    }
    if (n == 0) break;
    text.append(buf, static_cast<std::size_t>(n));
    if (text.size() > kMaxFileBytes) {
      error = "larger than " + std::to_string(kMaxFileBytes) + " bytes";
      ::close(fd);
      return false;
    }
  }
  ::close(fd);
  return true;
}

std::string string_field(const json& j, const char* key, bool& ok) {
  const auto it = j.find(key);
  ok = it != j.end() && it->is_string();
  return ok ? it->get<std::string>() : std::string();
}

AdaptationLoad check(const std::string& path, const json& j, std::uint64_t expected_fingerprint,
                     const std::vector<std::string>& expected_names) {
  if (!j.is_object()) return ignored(path, "not a JSON object");
  bool ok = false;
  if (string_field(j, "format", ok) != kAdaptationFormat || !ok)
    return ignored(path, std::string("\"format\" is not \"") + kAdaptationFormat + "\"");
  const auto version = j.find("version");
  if (version == j.end() || !version->is_number_integer())
    return ignored(path, "\"version\" is missing or not an integer");
  if (version->get<std::int64_t>() != kAdaptationVersion)
    return ignored(path, "format version " + std::to_string(version->get<std::int64_t>()) + ", this build reads " +
                             std::to_string(kAdaptationVersion));
  std::uint64_t fp = 0;
  const std::string fp_text = string_field(j, "fingerprint", ok);
  if (!ok || !parse_hex64(fp_text, fp)) return ignored(path, "\"fingerprint\" is not 16 hex digits");
  if (fp != expected_fingerprint)
    return ignored(path, "saved for another profile or period (fingerprint " + fp_text + ", this profile's " +
                             hex64(expected_fingerprint) + ")");
  const auto tick = j.find("saved_at_tick");
  if (tick == j.end() || !tick->is_number_unsigned()) return ignored(path, "\"saved_at_tick\" is not a count");
  const std::string law = string_field(j, "law", ok);
  if (!ok) return ignored(path, "\"law\" is missing");
  const auto names = j.find("names");
  const auto values = j.find("values");
  if (names == j.end() || !names->is_array()) return ignored(path, "\"names\" is not an array");
  if (values == j.end() || !values->is_array()) return ignored(path, "\"values\" is not an array");
  if (names->size() != expected_names.size())
    return ignored(path, "holds " + std::to_string(names->size()) + " adapted values, this law has " +
                             std::to_string(expected_names.size()));
  for (std::size_t i = 0; i < expected_names.size(); ++i) {
    const json& n = (*names)[i];
    if (!n.is_string() || n.get_ref<const std::string&>() != expected_names[i])
      return ignored(path, "value " + std::to_string(i) + " is named " + n.dump() + ", this law expects \"" +
                               expected_names[i] + "\"");
  }
  if (values->size() != expected_names.size())
    return ignored(path, "holds " + std::to_string(values->size()) + " values for " +
                             std::to_string(expected_names.size()) + " names");
  AdaptationLoad r;
  r.values.reserve(values->size());
  for (std::size_t i = 0; i < values->size(); ++i) {
    const json& v = (*values)[i];
    if (!v.is_number()) return ignored(path, "value " + std::to_string(i) + " (" + expected_names[i] + ") is not a number");
    const double d = v.get<double>();
    if (!std::isfinite(d)) return ignored(path, "value " + std::to_string(i) + " (" + expected_names[i] + ") is not finite");
    r.values.push_back(d);
  }
  r.status = AdaptationStatus::restored;
  r.saved_at_tick = tick->get<std::uint64_t>();
  r.law = law;
  r.message = "adaptation file " + path + ": " + std::to_string(r.values.size()) + " values of " + law +
              " saved at tick " + std::to_string(r.saved_at_tick);
  return r;
}

}  // namespace

std::uint64_t fingerprint(std::string_view text) {
  std::uint64_t h = 0xcbf29ce484222325ull;  // FNV-1a offset basis
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ull;  // FNV prime
  }
  return h;
}

const char* to_string(AdaptationStatus s) {
  switch (s) {
    case AdaptationStatus::absent: return "absent";
    case AdaptationStatus::restored: return "restored";
    case AdaptationStatus::ignored: return "ignored";
  }
  return "?";
}

std::string save_adaptation(const std::string& path, const AdaptationRecord& record) {
  try {
    if (record.names.size() != record.values.size())
      return "adaptation file " + path + ": not written: " + std::to_string(record.values.size()) + " values for " +
             std::to_string(record.names.size()) + " names";
    for (std::size_t i = 0; i < record.values.size(); ++i)
      if (!std::isfinite(record.values[i]))
        return "adaptation file " + path + ": not written: value " + std::to_string(i) + " (" + record.names[i] +
               ") is not finite";
    json j;
    j["format"] = kAdaptationFormat;
    j["version"] = kAdaptationVersion;
    j["profile"] = record.profile;
    j["fingerprint"] = hex64(record.fingerprint);
    j["law"] = record.law;
    j["saved_at_tick"] = record.saved_at_tick;
    j["names"] = record.names;
    j["values"] = record.values;
    // replace: a profile name that is not UTF-8 must not make the save throw.
    return write_file_atomically(path, j.dump(1, ' ', false, json::error_handler_t::replace) + "\n");
  } catch (const std::exception& e) {
    return "adaptation file " + path + ": not written: " + e.what();
  }
}

AdaptationLoad load_adaptation(const std::string& path, std::uint64_t expected_fingerprint,
                               const std::vector<std::string>& expected_names) {
  try {
    std::string text, error;
    bool absent = false;
    if (!read_file(path, text, absent, error)) {
      if (absent) return {};
      return ignored(path, error);
    }
    if (text.empty()) return ignored(path, "empty");
    const json j = json::parse(text, nullptr, /*allow_exceptions=*/false);
    if (j.is_discarded()) return ignored(path, "not valid JSON (corrupt or truncated)");
    return check(path, j, expected_fingerprint, expected_names);
  } catch (const std::exception& e) {
    return ignored(path, e.what());
  }
}

}  // namespace cmracd::daemon
