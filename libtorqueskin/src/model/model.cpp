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

namespace {
double at(double lo, double hi, double tau_hat) { return tau_hat == 0.0 ? lo : tau_hat == 1.0 ? hi : lo + tau_hat * (hi - lo); }
}  // namespace

void torques_at(const TorqueModel& model, double tau_hat, double* out) {
  if (!model.several_channels()) {
    out[0] = at(model.torque_min, model.torque_max, tau_hat);
    return;
  }
  for (size_t k = 0; k < model.channels.size(); ++k) out[k] = at(model.channels[k].min, model.channels[k].max, tau_hat);
}

std::vector<double> torques_at(const TorqueModel& model, double tau_hat) {
  std::vector<double> out(model.channel_count());
  torques_at(model, tau_hat, out.data());
  return out;
}

}  // namespace tsk
