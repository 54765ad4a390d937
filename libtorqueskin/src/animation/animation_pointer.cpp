#include "animation/animation_pointer.h"

#include <vector>

namespace tsk {

namespace {

constexpr const char* kExtension = "TSK_torque_skinning";

// The reference tokens of an RFC 6901 pointer, "~1" and "~0" unescaped; false when `p` is not one.
bool split_pointer(const std::string& p, std::vector<std::string>& tokens) {
  if (p.empty() || p[0] != '/') return false;
  std::string token;
  for (size_t i = 1; i <= p.size(); ++i) {
    if (i == p.size() || p[i] == '/') {
      tokens.push_back(token);
      token.clear();
    } else if (p[i] == '~') {
      if (i + 1 >= p.size() || (p[i + 1] != '0' && p[i + 1] != '1')) return false;
      token.push_back(p[i + 1] == '0' ? '~' : '/');
      ++i;
    } else {
      token.push_back(p[i]);
    }
  }
  return true;
}

// A glTF array index as a pointer spells it: decimal digits, no sign, no leading zero; bounded so
// that it fits the index types everywhere (glTF arrays are far shorter).
bool array_index(const std::string& token, long long& out) {
  if (token.empty() || token.size() > 9 || token.find_first_not_of("0123456789") != std::string::npos) return false;
  if (token.size() > 1 && token[0] == '0') return false;
  out = std::stoll(token);
  return true;
}

AnimationPointer malformed(const std::string& why) {
  AnimationPointer a;
  a.kind = PointerKind::Malformed;
  a.problem = why;
  return a;
}

}  // namespace

AnimationPointer parse_animation_pointer(const std::string& pointer) {
  std::vector<std::string> t;
  if (!split_pointer(pointer, t)) return malformed("is not a JSON pointer (RFC 6901: it must start with '/')");
  AnimationPointer a;
  a.kind = PointerKind::Other;
  if (t.size() == 3 && t[0] == "meshes" && t[2] == "weights") {
    if (!array_index(t[1], a.index)) return malformed("names mesh '" + t[1] + "', which is not an array index");
    a.kind = PointerKind::MeshWeights;
    return a;
  }
  if (t.size() < 2 || t[0] != "nodes") return a;
  const bool ours = t.size() >= 4 && t[2] == "extensions" && t[3] == kExtension;
  if (!array_index(t[1], a.index)) {
    if (ours || t.size() == 3) return malformed("names node '" + t[1] + "', which is not an array index");
    return a;
  }
  if (t.size() == 3) {
    if (t[2] == "translation") a.kind = PointerKind::NodeTranslation;
    if (t[2] == "rotation") a.kind = PointerKind::NodeRotation;
    if (t[2] == "scale") a.kind = PointerKind::NodeScale;
    if (t[2] == "weights") a.kind = PointerKind::NodeWeights;
    return a;
  }
  if (!ours) return a;
  const std::string forms = std::string("/nodes/N/extensions/") + kExtension + "/torque/value or .../torques/K/value";
  if (t.size() == 6 && t[4] == "torque" && t[5] == "value") {
    a.kind = PointerKind::Torque;
    return a;
  }
  if (t.size() == 7 && t[4] == "torques" && t[6] == "value") {
    if (!array_index(t[5], a.channel)) return malformed("names torque channel '" + t[5] + "', which is not an array index");
    a.kind = PointerKind::Torque;
    return a;
  }
  return malformed("is not an animatable property of " + std::string(kExtension) + " (the forms are " + forms + ")");
}

}  // namespace tsk
