#include "config/exact_numbers.hpp"

#include <array>
#include <charconv>
#include <locale>

namespace cmracd::config {

namespace {

// A num_put facet whose double output is std::to_chars' shortest round-trip
// form. Eigen's IOFormat and every `os << x` in the describe functions go
// through it, whatever precision they set.
class ExactNumPut : public std::num_put<char> {
 protected:
  iter_type do_put(iter_type out, std::ios_base& str, char fill, double v) const override {
    std::array<char, 64> buf{};
    const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
    if (r.ec != std::errc()) return std::num_put<char>::do_put(out, str, fill, v);
    for (const char* p = buf.data(); p != r.ptr; ++p) *out++ = *p;
    return out;
  }
  iter_type do_put(iter_type out, std::ios_base& str, char fill, long double v) const override {
    return do_put(out, str, fill, static_cast<double>(v));
  }
};

}  // namespace

void use_exact_numbers(std::ostream& os) { os.imbue(std::locale(os.getloc(), new ExactNumPut)); }

}  // namespace cmracd::config
