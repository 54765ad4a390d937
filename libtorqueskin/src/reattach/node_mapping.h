// The nodes of a fitted asset in a rewritten copy (`torqueskin reattach`), found by name: optimisers
// renumber, drop or add nodes and may reorder a skin's joints, but keep node names.
#pragma once
#include <torqueskin/model.h>
#include <torqueskin/skeleton.h>

#include <string>
#include <vector>

namespace tsk {

struct NodeMapping {
  std::vector<int> node;  // per node of the fitted asset: the rewritten asset's node of that name, or −1
};

// Maps every node of `fitted` whose name is unique there to the node of that name in `rewritten`
// (when unique there). `fitted_file`/`rewritten_file` name the files in messages.
NodeMapping map_nodes_by_name(const Skeleton& fitted, const Skeleton& rewritten);

// Checks that each of the model's nodes (torque joint, feature joints, paper frames) and each joint
// of the fitted skin (`fitted_joints`) has a node in the rewritten asset and that those joints are
// joints of the rewritten skin (`rewritten_joints`); then rewrites the model's node indices.
// Throws tsk::Error "REWRITTEN: /skins/S/joints: ...; ..." naming the missing joints.
void remap_model_nodes(TorqueModel& model, const NodeMapping& map, const Skeleton& fitted, const std::vector<int>& fitted_joints,
                       const std::vector<int>& rewritten_joints, int rewritten_skin, const std::string& rewritten_file);

}  // namespace tsk
