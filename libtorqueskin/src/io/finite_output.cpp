// non_finite_output_message (<torqueskin/output_safety.h>): the one wording for a NaN or infinity an
// output would carry (eval's CSV and report; fit and pose have their own for glTF arrays).
#include <torqueskin/output_safety.h>

#include <cmath>

namespace tsk {

std::string non_finite_output_message(const std::string& output, const std::string& where, double value, const std::string& what_to_do) {
  const char* what = std::isnan(value) ? "NaN" : (value > 0 ? "+infinity" : "-infinity");
  return output + ": not written: " + where + " is " + what + " (not a finite number); " + what_to_do;
}

}  // namespace tsk
