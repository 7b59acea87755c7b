#include "config/law_check.hpp"

namespace cmracd::config {

void fail_at_field(const YamlSection& controller, const std::string& field, const std::string& rule) {
  YamlSection at = controller;
  std::string rest = field;
  for (std::size_t dot = rest.find('.'); dot != std::string::npos; dot = rest.find('.')) {
    const std::optional<YamlSection> next = at.section_if(rest.substr(0, dot));
    if (!next) break;
    at = *next;
    rest = rest.substr(dot + 1);
  }
  const bool given = rest.find('.') == std::string::npos && at.has(rest);
  at.fail(rest, given ? rule : rule + " (" + field + " is not given: its default is used)");
}

}  // namespace cmracd::config
