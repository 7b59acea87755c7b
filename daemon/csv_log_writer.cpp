#include "daemon/csv_log_writer.hpp"

#include <cerrno>
#include <charconv>
#include <chrono>
#include <cstring>
#include <stdexcept>

namespace cmracd::daemon {

std::string csv_header(const CsvColumns& c) {
  std::string h = "t,r,ym,y,u";
  if (c.with_y_true) h += ",y_true";
  h += ",u_command,e_c,e_i,adaptation_error";
  for (const auto& n : c.theta_names) h += "," + n;
  for (const auto& n : c.estimate_names) h += "," + n;
  for (const auto& n : c.closed_loop_names) h += "," + n;
  h += ",saturated,rate_limited,control_flags,supervisor_state,active_faults\n";
  return h;
}

namespace {

// std::to_chars with printf's %.9g / %.6f semantics, without printf's locale
// and format-string parsing: the writer thread formats 100 000 rows a second
// of the 1 kHz water brake, and snprintf was its bottleneck (1.0 s of the
// simulated hour's 1.7 s).
class LineBuilder {
 public:
  LineBuilder(char* buf, int size) : p_(buf), end_(buf + size - 1) {}  // one byte kept for safety
  void number(double v, std::chars_format f, int precision) {
    const auto r = std::to_chars(p_, end_, v, f, precision);
    if (r.ec == std::errc()) p_ = r.ptr;
  }
  void integer(unsigned v) {
    const auto r = std::to_chars(p_, end_, v);
    if (r.ec == std::errc()) p_ = r.ptr;
  }
  void put(char c) {
    if (p_ < end_) *p_++ = c;
  }
  void field(double v) {
    put(',');
    number(v, std::chars_format::general, 9);
  }
  char* end() const { return p_; }

 private:
  char* p_;
  char* end_;
};

}  // namespace

int format_csv_line(const CsvColumns& c, const TelemetryRecord& r, char* buf, int size) {
  LineBuilder b(buf, size);
  b.number(r.t_s, std::chars_format::fixed, 6);
  b.field(r.r);
  b.field(r.ym);
  b.field(r.y);
  b.field(r.u);
  if (c.with_y_true) b.field(r.y_true);
  b.field(r.u_command);
  b.field(r.e_c);
  b.field(r.e_i);
  b.field(r.adaptation_error);
  for (std::size_t i = 0; i < c.theta_names.size(); ++i) b.field(r.theta[i]);
  for (std::size_t i = 0; i < c.estimate_names.size(); ++i) b.field(r.estimates[i]);
  for (std::size_t i = 0; i < c.closed_loop_names.size(); ++i) b.field(r.closed_loop_errors[i]);
  b.put(',');
  b.integer(r.saturated ? 1u : 0u);
  b.put(',');
  b.integer(r.rate_limited ? 1u : 0u);
  b.put(',');
  b.integer(r.control_flags);
  b.put(',');
  b.integer(r.supervisor_state);
  b.put(',');
  b.integer(r.active_faults);
  b.put('\n');
  return static_cast<int>(b.end() - buf);
}

CsvLogWriter::CsvLogWriter(const std::string& path, CsvColumns columns, SpscRing<TelemetryRecord>& ring)
    : columns_(std::move(columns)), ring_(ring), path_(path) {
  if (columns_.theta_names.size() > control::kMaxTelemetryParameters ||
      columns_.estimate_names.size() > control::kMaxTelemetryParameters ||
      columns_.closed_loop_names.size() > control::kMaxTelemetryParameters)
    throw std::invalid_argument("CSV log: more parameter columns than a telemetry record holds");
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw std::runtime_error("cannot open log file '" + path + "': " + std::strerror(errno));
  const std::string header = csv_header(columns_);
  std::fputs(header.c_str(), file_);
}

CsvLogWriter::~CsvLogWriter() { stop(); }

void CsvLogWriter::start() {
  if (running_.exchange(true)) return;
  thread_ = std::thread([this] { run(); });
}

bool CsvLogWriter::drain_once() {
  char line[2048];
  TelemetryRecord rec;
  bool any = false;
  while (ring_.try_pop(rec)) {
    const int n = format_csv_line(columns_, rec, line, static_cast<int>(sizeof line));
    std::fwrite(line, 1, static_cast<std::size_t>(n), file_);
    written_.fetch_add(1, std::memory_order_relaxed);
    any = true;
  }
  return any;
}

void CsvLogWriter::run() {
  while (running_.load(std::memory_order_acquire)) {
    if (!drain_once()) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

void CsvLogWriter::stop() {
  if (running_.exchange(false) && thread_.joinable()) thread_.join();
  if (file_) {
    drain_once();  // whatever the tick pushed after the thread's last pass
    std::fclose(file_);
    file_ = nullptr;
  }
}

}  // namespace cmracd::daemon
