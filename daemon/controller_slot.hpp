#pragma once
// The loop holds "a controller" without knowing which law it is
// (ros2_control's controller_interface): a virtual step per tick — one
// indirect call, no allocation — around any law of control/ with the
// Config + State + `double step(State&, const ControlInput&) const` shape.
// The law and its state are built at configure time.
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "control/common/controller_io.hpp"
#include "control/law_resume.hpp"

namespace cmracd::daemon {

// Column names for the log, as each law names them (Law::telemetry_columns()).
using TelemetryNames = control::TelemetryColumns;

class ControllerSlot {
 public:
  virtual ~ControllerSlot() = default;
  const TelemetryNames& names() const { return names_; }
  void set_names(TelemetryNames n) { names_ = std::move(n); }
  // Restart from an operating point: output y0, command u0, reference r0.
  virtual void reset(double y0, double u0, double r0) = 0;
  // Re-entry after a gap (control/law_resume.hpp): adapted parameters and
  // estimates kept, signals re-seated at the operating point.
  virtual void resume(double y0, double u0, double r0) = 0;
  // Ticks of fresh samples the law needs after resume() before it may adapt.
  virtual std::int64_t refill_ticks() const = 0;
  virtual double step(const control::ControlInput& in) = 0;
  virtual const control::ControlTelemetry& telemetry() const = 0;

 private:
  TelemetryNames names_;
};

template <class Law>
class LawSlot final : public ControllerSlot {
 public:
  explicit LawSlot(Law law) : law_(std::move(law)) { reset(0.0, 0.0, 0.0); }

  void reset(double y0, double u0, double r0) override { state_ = law_.initial_state(y0, u0, r0); }
  void resume(double y0, double u0, double r0) override { state_ = control::resume_state(law_, state_, y0, u0, r0); }
  std::int64_t refill_ticks() const override { return control::refill_ticks(law_); }
  double step(const control::ControlInput& in) override { return law_.step(state_, in); }
  const control::ControlTelemetry& telemetry() const override { return state_.telemetry; }

  const Law& law() const { return law_; }
  typename Law::State& state() { return state_; }

 private:
  Law law_;
  typename Law::State state_{};
};

template <class Law>
std::unique_ptr<ControllerSlot> make_slot(Law law) {
  auto slot = std::make_unique<LawSlot<Law>>(std::move(law));
  slot->set_names(Law::telemetry_columns());
  return slot;
}

}  // namespace cmracd::daemon
