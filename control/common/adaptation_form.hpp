#pragma once
// Which form of an adaptive law a controller runs.
#include <stdexcept>
#include <string>

namespace cmracd::control {

enum class AdaptationForm {
  seed,    // the thesis's equations exactly (its sgn, N_i / N_c, time alignment)
  robust,  // time-aligned normalized laws with projection, leakage, dead zone, freezing
};

inline AdaptationForm adaptation_form_from_string(const std::string& s) {
  if (s == "seed") return AdaptationForm::seed;
  if (s == "robust") return AdaptationForm::robust;
  throw std::invalid_argument("adaptation form must be 'seed' or 'robust', got '" + s + "'");
}

inline const char* to_string(AdaptationForm f) { return f == AdaptationForm::seed ? "seed" : "robust"; }

}  // namespace cmracd::control
