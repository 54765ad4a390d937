// What the public model header declares beyond its data: names of its enumerations.
#include <torqueskin/model.h>

namespace tsk {

const char* formulation_name(Formulation f) { return f == Formulation::Paper ? "paper" : "lbs-relative"; }

}  // namespace tsk
