// Inverse dynamics of a skinned limb (docs/dynamics.md has the physics and its assumptions):
// 1. mass properties per segment (skin joint) from the skinned mesh's volume times a density;
// 2. the moment a joint must supply to move the chain it drives (its subtree) along a motion, with
//    gravity and held payloads, by Newton–Euler over the subtree;
// 3. `torqueskin torque`: that moment over an animation clip of a fitted asset, written as the clip's
//    KHR_animation_pointer torque track (schemas/README.md, "Animating the torque").
//
// Units: metres (glTF), kilograms, seconds, N·m. World space is the asset's; gravity is along −Y.
#pragma once
#include <torqueskin/fitted_asset.h>
#include <torqueskin/mesh_geometry.h>
#include <torqueskin/types.h>

#include <string>
#include <vector>

namespace tsk {

constexpr double kMuscleDensity = 1060.0;  // kg/m³, skeletal muscle: the default density of every segment
constexpr double kStandardGravity = 9.81;  // m/s²

// A closed (or nearly closed: open boundary loops are capped) triangle surface in world space at the
// rest pose, with skin weights per vertex in CSR form over `segment_count` segments.
struct SkinnedSurface {
  std::vector<Vec3> positions;
  std::vector<Triangle> triangles;
  std::vector<uint32_t> influence_offset;  // positions.size() + 1
  std::vector<uint16_t> influence_segment;
  std::vector<double> influence_weight;
  size_t segment_count = 0;
  std::vector<std::string> segment_names;  // for messages (the joints' names); empty: "segment K"
};

// One segment's share of the body, at the rest pose, world axes.
struct SegmentMass {
  double volume = 0;            // m³
  double mass = 0;              // kg
  Vec3 com = Vec3::Zero();      // m, world, rest pose
  Mat3 inertia = Mat3::Zero();  // kg·m² about the COM, world axes at rest
  Vec3 axis = Vec3::UnitY();    // the segment's long axis (principal direction of its skinned vertices)
};

struct MassProperties {
  std::vector<SegmentMass> segments;  // per segment (skin joint, the skin's order)
  double closed_volume = 0;           // volume of the capped surface (signed tetrahedra): Σ segments' volumes ≈ this
  size_t boundary_loops = 0;          // open boundary loops capped with a fan from their centroid
};

// Mass properties of every segment of `surface` at `density` (kg/m³). `what` names the mesh in errors
// ("FILE: mesh NAME"). Throws tsk::Error when the capped surface's volume is not positive (inside out,
// flat, or not a surface), naming `what`, or when a boundary edge is used twice (not a manifold).
MassProperties mass_properties(const SkinnedSurface& surface, double density, const std::string& what);

// The welded rest surface of a fitted asset's mesh with its skin weights (segments = the skin's joints).
SkinnedSurface welded_rest_surface(const FittedAsset& asset);

// A point mass held at a node (a hand holding a dumbbell at the wrist).
struct Payload {
  double mass = 0;  // kg
  int node = -1;
};

// A motion of the whole node hierarchy: per frame its time (s, strictly increasing) and every node's
// local transform (as Evaluator::evaluate takes).
struct Motion {
  std::vector<double> times;
  std::vector<std::vector<Mat4>> locals;
};

struct DynamicsOptions {
  Vec3 gravity = Vec3(0, -kStandardGravity, 0);
  // Derivatives by a local polynomial least-squares fit over 2·h + 1 frames (Savitzky–Golay: cubic on
  // a centred window, quartic where it is one-sided at the ends; exact for constant acceleration); h = 0
  // or 1: a quadratic through 3 frames.
  int smoothing_half_width = 2;
  // The axis (in the torque joint's parent frame) the scalar torque is the component along; zero: the
  // joint's dominant rotation axis over the motion (docs/dynamics.md, "The scalar torque").
  Vec3 axis = Vec3::Zero();
};

struct JointTorque {
  std::vector<double> times;
  std::vector<double> torque;       // N·m per frame: moment · axis (positive = flexing, against the load)
  std::vector<Vec3> moment;         // N·m per frame, world: the moment the joint supplies to its subtree
  Vec3 axis_parent = Vec3::Zero();  // the axis in the parent's frame
  std::vector<std::string> warnings;
};

// The moment the joint `torque_node` supplies over `motion`. `segment_nodes[s]` is the node segment s
// of `masses` moves with (the skin's joints); segments outside the joint's subtree are not part of the
// chain it drives. Throws tsk::Error for fewer than 3 frames, times not increasing, a payload node not
// in the joint's subtree, or sizes that do not match the skeleton.
JointTorque joint_torque(const Skeleton& skeleton, const std::vector<int>& segment_nodes, const MassProperties& masses, int torque_node,
                         const std::vector<Payload>& payloads, const Motion& motion, const DynamicsOptions& options = {});

// `torqueskin torque MODEL --animation NAME --payload MASS@JOINT ... -o OUT`.
struct PayloadSpec {
  double mass = 0;
  std::string joint;  // node name or decimal index
};
struct ClipTorqueOptions {
  std::string clip;                   // name or decimal index
  std::vector<PayloadSpec> payloads;  // none: the limb alone
  double density = kMuscleDensity;
  std::string channel;  // the channel's joint (name or index); empty: the only channel
  std::string node;     // the node carrying TSK_torque_skinning; empty: the only one
  double rate = 30.0;   // frames per second the clip is sampled at
};
struct ClipTorqueReport {
  std::string clip, channel_joint, unit;
  size_t frames = 0, clamped = 0;
  double start = 0, end = 0;
  double peak = 0, lowest = 0, mean = 0;          // of the unclamped torque: largest, smallest, mean over the frames
  double min = 0, max = 0;                        // the channel's range the track was clamped to
  double closed_volume = 0, segments_volume = 0;  // m³: the capped mesh's, and the sum of every segment's
  double chain_mass = 0;                          // kg: the segments the joint drives (payload excluded)
  double seconds = 0;                             // time of the dynamics (sampling + inverse dynamics), for the speed target
  bool replaced = false;                          // an existing torque track of this clip and channel was replaced
  std::vector<std::string> warnings;
};
// Reads `model_path`, computes the torque of the channel's joint over the clip and writes `output` (the
// input asset with the clip's torque track, KHR_animation_pointer, LINEAR) atomically. Throws
// tsk::Error for bad input (an unknown clip, a clip without the joint's rotation, a mesh without
// volume); tsk::FileError for a bad option (a payload joint not in the chain, an unknown --channel, a
// non-positive or non-finite mass or density) and when `output` would replace an input.
ClipTorqueReport write_clip_torque(const std::string& model_path, const std::string& output, const ClipTorqueOptions& options);

}  // namespace tsk
