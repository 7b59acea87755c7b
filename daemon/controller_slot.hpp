#pragma once
// The loop holds "a controller" without knowing which law it is
// (ros2_control's controller_interface): a virtual step per tick — one
// indirect call, no allocation — around any law of control/ with the
// Config + State + `double step(State&, const ControlInput&) const` shape.
// The law and its state are built at configure time.
//
// Warm start (issue 12, item 6): the adapted part of the state
// (control/law_snapshot.hpp) can be exported, and a saved one set as the warm
// start that every later reset() applies on top of initial_state().
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "control/common/controller_io.hpp"
#include "control/law_resume.hpp"
#include "control/law_snapshot.hpp"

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

  // The adapted part of the state, as named doubles (control/law_snapshot.hpp).
  virtual std::size_t adapted_size() const = 0;
  virtual const std::vector<std::string>& adapted_names() const = 0;
  // The law, for the saved file ("CMRAC-2 robust rls").
  virtual const std::string& law_description() const = 0;
  // Writes adapted_size() values; allocates nothing.
  virtual void export_adapted(double* out) const = 0;
  // Checks `values` as import_adapted() does (all or nothing, on a scratch
  // state) and keeps them: every later reset() starts from initial_state()
  // and then applies them. False with the reason in *why; the slot is then unchanged.
  virtual bool set_warm_start(const std::vector<double>& values, std::string* why) = 0;
  // Back to the profile's initial parameters from the next reset() on.
  virtual void clear_warm_start() = 0;
  virtual bool has_warm_start() const = 0;

 private:
  TelemetryNames names_;
};

template <class Law>
class LawSlot final : public ControllerSlot {
 public:
  explicit LawSlot(Law law)
      : law_(std::move(law)),
        adapted_names_(control::adapted_names(law_)),
        law_description_(control::law_description(law_)),
        warm_start_(adapted_names_.size(), 0.0) {
    reset(0.0, 0.0, 0.0);
  }

  void reset(double y0, double u0, double r0) override {
    state_ = law_.initial_state(y0, u0, r0);
    // Validated by set_warm_start(); the import checks it again and applies all of it or nothing.
    if (has_warm_start_) control::import_adapted(law_, state_, warm_start_.data(), warm_start_.size(), nullptr);
  }
  void resume(double y0, double u0, double r0) override { state_ = control::resume_state(law_, state_, y0, u0, r0); }
  std::int64_t refill_ticks() const override { return control::refill_ticks(law_); }
  double step(const control::ControlInput& in) override { return law_.step(state_, in); }
  const control::ControlTelemetry& telemetry() const override { return state_.telemetry; }

  std::size_t adapted_size() const override { return adapted_names_.size(); }
  const std::vector<std::string>& adapted_names() const override { return adapted_names_; }
  const std::string& law_description() const override { return law_description_; }
  void export_adapted(double* out) const override { control::export_adapted(law_, state_, out); }
  bool set_warm_start(const std::vector<double>& values, std::string* why) override {
    typename Law::State scratch = state_;
    if (!control::import_adapted(law_, scratch, values.data(), values.size(), why)) return false;
    std::copy(values.begin(), values.end(), warm_start_.begin());  // same size: checked by the import
    has_warm_start_ = true;
    return true;
  }
  void clear_warm_start() override { has_warm_start_ = false; }
  bool has_warm_start() const override { return has_warm_start_; }

  const Law& law() const { return law_; }
  typename Law::State& state() { return state_; }

 private:
  Law law_;
  typename Law::State state_{};
  std::vector<std::string> adapted_names_;
  std::string law_description_;
  std::vector<double> warm_start_;  // adapted_size() values, allocated here once
  bool has_warm_start_ = false;
};

template <class Law>
std::unique_ptr<ControllerSlot> make_slot(Law law) {
  auto slot = std::make_unique<LawSlot<Law>>(std::move(law));
  slot->set_names(Law::telemetry_columns());
  return slot;
}

}  // namespace cmracd::daemon
