#pragma once
// A configuration rule a law refuses, naming the broken field as the
// profile's key path below `controller:` ("robust.bounds.upper",
// "scaling.output_min"). The law is the one place that checks the rule;
// config/law_check.hpp turns the field into the key's file and line. (hal/
// does the same with hal::ConfigurationError, DESIGN.md.)
#include <stdexcept>
#include <string>
#include <utility>

namespace cmracd::control {

class RuleViolation : public std::invalid_argument {
 public:
  RuleViolation(std::string field, const std::string& message)
      : std::invalid_argument(message), field_(std::move(field)) {}
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

}  // namespace cmracd::control
