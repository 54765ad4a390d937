// What the public model header declares beyond its data: names of its enumerations.
#include <torqueskin/model.h>

#include <string>

namespace tsk {

const char* formulation_name(Formulation f) {
  switch (f) {
    case Formulation::Paper: return "paper";
    case Formulation::Rest: return "rest";
    case Formulation::RestLinear: return "rest-linear";
    case Formulation::LbsRelative: break;
  }
  return "lbs-relative";
}

bool formulation_from_name(const std::string& name, Formulation& out) {
  for (Formulation f : {Formulation::LbsRelative, Formulation::Paper, Formulation::Rest, Formulation::RestLinear})
    if (name == formulation_name(f)) {
      out = f;
      return true;
    }
  return false;
}

}  // namespace tsk
