#pragma once
// A vector written as a YAML flow list, "[a, b, c]", for the resolved
// profile (--check-config). Full precision is asked for; the stream's
// exact-number facet (config/exact_numbers.hpp) then writes the shortest
// form that reads back to the same double.
#include <Eigen/Core>

namespace cmracd::config {

inline const Eigen::IOFormat& yaml_list_format() {
  static const Eigen::IOFormat format(Eigen::FullPrecision, Eigen::DontAlignCols, ", ", ", ", "", "", "[", "]");
  return format;
}

// `os << yaml_list(v)`; v (a column vector) must outlive the expression.
template <class Vector>
auto yaml_list(const Vector& v) {
  return v.transpose().format(yaml_list_format());
}

}  // namespace cmracd::config
