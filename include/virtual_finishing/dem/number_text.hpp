// Decimal text of a double that reads back as the same double, for values that are written to be
// read again or that key a cache (a log, an override, an SD-card header).
#pragma once

#include <string>

namespace vf::dem {

// Shortest of %.15g, %.16g, %.17g that reads back as the same double, C locale: 0.05, not
// 0.050000000000000003.
std::string number_text(double v);

}  // namespace vf::dem
