#include "virtual_finishing/dem/number_text.hpp"

#include <iomanip>
#include <locale>
#include <sstream>

namespace vf::dem {

std::string number_text(double v) {
  std::string text;
  for (int p = 15; p <= 17; ++p) {
    std::ostringstream s;
    s.imbue(std::locale::classic());
    s << std::setprecision(p) << v;
    text = s.str();
    std::istringstream back(text);
    back.imbue(std::locale::classic());
    double r = 0.0;
    back >> r;
    if (r == v) break;
  }
  return text;
}

}  // namespace vf::dem
