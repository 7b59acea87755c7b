#pragma once
// The adapted state on disk (issue 12, item 6): one JSON file in the state
// directory, written atomically (write path.tmp, fsync, rename over path,
// fsync the directory), so that a crash at any point leaves either the old
// file or the new one, never a mix. Stamped with a fingerprint of the profile
// parts the values depend on: a file from another profile, another law or
// another period is reported and ignored, never applied.
//
//   {"format": "cmracd-adaptation", "version": 1, "profile": name,
//    "fingerprint": "16 hex digits", "law": "CMRAC-2 robust rls",
//    "saved_at_tick": n, "names": [...], "values": [...]}
//
// Doubles are written as the shortest text that reads back to the same bits
// (nlohmann-json's Grisu2), so a save/load round trip is exact.
// Configure/shutdown-time code (allocates, does I/O): never on the tick path.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace cmracd::daemon {

inline constexpr const char* kAdaptationFormat = "cmracd-adaptation";
inline constexpr int kAdaptationVersion = 1;

// FNV-1a, 64 bits, of the text (e.g. the resolved controller section and the period).
std::uint64_t fingerprint(std::string_view text);

struct AdaptationRecord {
  std::string profile;            // the profile's name, for the reader
  std::uint64_t fingerprint = 0;  // of the profile parts the values depend on
  std::string law;                // ControllerSlot::law_description()
  std::uint64_t saved_at_tick = 0;
  std::vector<std::string> names;  // ControllerSlot::adapted_names()
  std::vector<double> values;      // the same size, finite
};

// Writes the record atomically. Empty on success, else a message naming the
// path, the step that failed (open, write, fsync, close, rename, directory
// open / fsync) and strerror. path.tmp is removed on failure. Never throws.
std::string save_adaptation(const std::string& path, const AdaptationRecord& record);

enum class AdaptationStatus {
  absent,    // no file: a cold start, nothing to report
  restored,  // format, fingerprint and names match: values is the warm start
  ignored,   // the file exists but is unreadable, corrupt or does not match: message says why
};

const char* to_string(AdaptationStatus s);

struct AdaptationLoad {
  AdaptationStatus status = AdaptationStatus::absent;
  std::vector<double> values;      // restored only
  std::uint64_t saved_at_tick = 0;  // restored only
  std::string law;                 // restored only
  std::string message;             // ignored: why, naming the file; restored: what was read
};

// Reads path and checks it against what this run expects. Never throws.
AdaptationLoad load_adaptation(const std::string& path, std::uint64_t expected_fingerprint,
                               const std::vector<std::string>& expected_names);

}  // namespace cmracd::daemon
