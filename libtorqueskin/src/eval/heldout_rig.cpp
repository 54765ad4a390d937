// A held-out manifest is measured with the training manifest's fit, vertex by vertex and node by
// node: one of another rig would be read out of bounds or compared against the wrong vertices, so it
// is refused before anything is measured.
#include "eval/heldout_rig.h"

#include <torqueskin/skeleton.h>

namespace tsk {

namespace {

std::string count_mismatch(const std::string& what, size_t training, size_t heldout) {
  return what + " " + std::to_string(heldout) + " (the training rig has " + std::to_string(training) + ")";
}

// The first difference between the two rigs, or "" when they match.
std::string rig_difference(const ExampleSet& training, const ExampleSet& heldout) {
  if (heldout.rig.vertex_count() != training.rig.vertex_count())
    return count_mismatch("glTF vertices", training.rig.vertex_count(), heldout.rig.vertex_count());
  if (heldout.weld.representative.size() != training.weld.representative.size())
    return count_mismatch("welded vertices", training.weld.representative.size(), heldout.weld.representative.size());
  if (heldout.triangles.size() != training.triangles.size())
    return count_mismatch("welded triangles", training.triangles.size(), heldout.triangles.size());
  for (size_t t = 0; t < training.triangles.size(); ++t)
    if (heldout.triangles[t] != training.triangles[t]) return "welded triangle " + std::to_string(t) + " has other vertices";
  if (heldout.skeleton.size() != training.skeleton.size())
    return count_mismatch("nodes", training.skeleton.size(), heldout.skeleton.size());
  for (size_t n = 0; n < training.skeleton.size(); ++n)
    if (heldout.skeleton.name[n] != training.skeleton.name[n])
      return "node " + std::to_string(n) + " is named '" + heldout.skeleton.name[n] + "' (the training rig's is '" +
             training.skeleton.name[n] + "')";
  if (heldout.torque_node != training.torque_node)
    return "torque joint " + heldout.skeleton.label(heldout.torque_node) + " (the training manifest's is " +
           training.skeleton.label(training.torque_node) + ")";
  return "";
}

}  // namespace

void check_heldout_rig(const ExampleSet& training, const ExampleSet& heldout) {
  const std::string difference = rig_difference(training, heldout);
  if (difference.empty()) return;
  throw Error(heldout.manifest.path + ": not a held-out set for the rig of " + training.manifest.path + ": it has " + difference +
              "; give --heldout a manifest of examples of the same rig (the same rig file and torque joint)");
}

void check_heldout_channels(const ExampleSet& training, const ExampleSet& heldout) {
  if (heldout.channels.size() != training.channels.size())
    throw Error(heldout.manifest.path + ": has " + std::to_string(heldout.channels.size()) +
                (heldout.channels.size() == 1 ? " torque channel" : " torque channels") + ", the training manifest " +
                std::to_string(training.channels.size()) + "; list the same channels in both");
  for (size_t k = 0; k < training.channels.size(); ++k)
    if (heldout.channels[k].node != training.channels[k].node)
      throw Error(heldout.manifest.path + ": /torques/" + std::to_string(k) + ": channel '" + heldout.channels[k].name +
                  "' is not the training manifest's channel " + std::to_string(k) + " ('" + training.channels[k].name +
                  "'); list the channels in the same order");
}

}  // namespace tsk
