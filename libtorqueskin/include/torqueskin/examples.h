// Example sets: the training data of a fit, loaded from a manifest (schemas/examples.schema.json)
// from disk or from memory.
//
// Inputs: a manifest naming the rig glTF (.glb/.gltf with one skinned mesh node, or the one named by
// "mesh"), the torque joint and range, and example glTF files (each the rig's node hierarchy, posed,
// and the rig's mesh node holding the example's shape, same primitives and vertex order).
// Outputs: an ExampleSet: the rig (Skeleton, MeshGeometry), its welded surface, and per example its
// pose, shape and plain linear-blend-skinning shape.
//
// Shapes: `local` arrays have one Mat4 per rig node (Skeleton::size()); `shape`, `lbs`, `bind`, `rest`
// one Vec3 per welded vertex (weld.size()); MeshGeometry arrays are per glTF vertex (weld.weld_map maps
// glTF vertex → welded vertex). Positions are in world space, in the rig's units.
#pragma once
#include <torqueskin/mesh_geometry.h>
#include <torqueskin/skeleton.h>
#include <torqueskin/types.h>

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace tsk {

struct ManifestExample {
  std::string file;             // resolved against the manifest's folder
  double torque = 0.0;          // one-channel manifests ("torque": {...})
  std::vector<double> torques;  // several-channel manifests ("torques": [...]): per channel, in its order
};

// One torque channel of a several-channel manifest (`"torques": [...]`).
struct ManifestChannel {
  std::string joint;  // node name, or a decimal node index; also the key examples name it by
  std::optional<double> min, max;
  std::string unit = "N*m";
};

// The manifest as read (schemas/examples.schema.json).
struct Manifest {
  std::string path;          // the manifest file itself (or the name given for one in memory)
  std::string rig;           // resolved path
  std::string mesh;          // skinned mesh node name; empty = the only skinned mesh node
  std::string torque_joint;  // node name, or a decimal node index
  std::optional<double> torque_min, torque_max;
  std::string unit = "N*m";
  // `"torques": [...]` with two or more channels; empty for the one-channel `"torque": {...}` form
  // (a `"torques"` array of one channel is read as that form).
  std::vector<ManifestChannel> channels;
  std::vector<ManifestExample> examples;
};

struct Example {
  std::string file;
  double torque = 0.0;          // channel 0's
  std::vector<double> torques;  // per channel (one entry for a one-channel set)
  std::vector<Mat4> local;      // per rig node: the example pose (rest where the example lacks the node)
  std::vector<Vec3> shape;      // per welded vertex: the example's world-space positions
  std::vector<Vec3> lbs;        // per welded vertex: linear blend skinning at the example pose
};

// A torque channel of an example set: the joint it acts on and its trained range.
struct TorqueChannelRange {
  std::string name;  // as the manifest names it (the key of each example's torque object)
  int node = -1;
  double min = 0.0, max = 1.0;
  std::string unit = "N*m";
};

struct ExampleSet {
  Manifest manifest;
  Skeleton skeleton;
  MeshGeometry rig;  // the skinned mesh, per glTF vertex
  WeldedMesh weld;
  std::vector<Triangle> triangles;  // welded, degenerate (zero rest area) ones removed
  std::vector<Vec3> bind;           // per welded vertex: bind-space position (LBS input)
  std::vector<Vec3> rest;           // per welded vertex: the rest shape (LBS at the rest pose)
  int torque_node = -1;             // channel 0's joint and range
  double torque_min = 0.0, torque_max = 1.0;
  std::vector<TorqueChannelRange> channels;  // every channel, channel 0 first (one entry for a one-channel set)
  std::vector<Example> examples;
  std::vector<std::string> warnings;

  // Normalised torque τ̂ of example i (channel 0), and of channel k.
  double tau_hat(size_t i) const;
  double tau_hat(size_t i, size_t k) const;
  bool several_channels() const { return channels.size() > 1; }
  double limb_length() const;  // rest bounding-box diagonal, the length scale for reported errors
};

// Loads everything. Throws tsk::Error naming the file and what is wrong (missing file, joint not
// found, vertex count mismatch, NaN positions, no example at the minimum or maximum torque, ...).
// With require_extremes false (held-out sets), examples need not sit at the torque range's ends.
ExampleSet load_example_set(const std::string& manifest_path, bool require_extremes = true);

// Supplies the bytes of a file the manifest refers to (the rig, the examples, a .gltf's external
// buffers). `uri` is the reference resolved against the manifest's folder and normalised
// lexically ("examples/007.glb", "rig.bin" for a manifest_name without a folder). Throw tsk::Error
// (naming the file) when there is no such file.
using FileReader = std::function<std::string(const std::string& uri)>;

// As load_example_set, from a manifest's JSON text; every file is read through `read_file`.
// `manifest_name` names the manifest in messages (and its folder, if it has one, prefixes the URIs).
ExampleSet load_example_set_from_memory(const std::string& manifest_text, const std::string& manifest_name, const FileReader& read_file,
                                        bool require_extremes = true);

// One example file measured against a rig: its shape (per glTF vertex of the rig's mesh, world space)
// and its pose (per rig node, matched by node name as in an ExampleSet).
struct ExampleShape {
  std::vector<Vec3> positions;             // per glTF vertex
  std::vector<Mat4> local;                 // per rig node
  std::vector<std::string> pose_warnings;  // about `local` (node names the rig lacks)
  std::optional<double> torque;            // the file's asset.extras.torque, when it has one
};

// `mesh_node_name`: the rig's mesh node (the example's mesh node of that name is read); `rig_mesh`:
// the rig's mesh, whose vertex count and split into primitives the example must keep (the check fit
// makes, with its message). Throws tsk::Error naming the file.
ExampleShape load_example_shape(const std::string& path, const Skeleton& rig_skeleton, const std::string& mesh_node_name,
                                const MeshGeometry& rig_mesh);

}  // namespace tsk
