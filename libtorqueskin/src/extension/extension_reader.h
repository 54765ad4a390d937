// The one reader of TSK_torque_skinning's rules (schemas/README.md, schemas/node.TSK_torque_skinning
// .schema.json). Every structural and semantic rule of the layout lives here once, with its code of
// lint/codes.h: placement on a skinned triangle mesh, every property's type and range, every
// accessor's componentType/type/count derived from the rest of the data, every stored index in range,
// orderings, the weld, the active set, the incidence lists, the factor's structure, and the areas and
// rest frames against restPositions. Findings go to an IssueSink: `torqueskin lint` collects them all,
// read_tsk_extension (load) throws on the first error. What the reader cannot know from the extension
// and the asset's structure (the factor against the Laplacian, welded vertices' bind positions, the
// smoke evaluation) is lint's (lint/extension_checks.h, lint/numeric_checks.h).
#pragma once
#include <torqueskin/model.h>

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "issues/issue_sink.h"

namespace tsk {

// The extension's tolerances, one place for the reader and lint's cross-checks.
inline constexpr double kUnitQuaternionTolerance = 1e-5;  // |q| − 1 of a float32 rest rotation
inline constexpr double kAreaTolerance = 1e-5;            // relative to the rest triangle's area (spec V10)
inline constexpr double kFrameTolerance = 1e-5;           // |V·V⁻¹ − I| relative to |V|·|V⁻¹|
inline constexpr double kFactorTolerance = 1e-5;          // lint's factor test, row-wise (lint/numeric_checks.h)
// glTF vertices welded together lie within 1e-6 × the bounding-box diagonal (mesh/weld.h, spec V6);
// the small margin covers the rounding of the diagonal itself.
inline constexpr double kWeldTolerance = 1e-6 * (1.0 + 1e-6);

// What the reader needs of an accessor the extension names.
struct ExtensionAccessor {
  bool valid = false;  // componentType and type are valid glTF
  int component_type = 0;
  std::string type;  // "SCALAR", "VEC3", ...
  uint64_t count = 0;
  bool normalized = false, sparse = false;
  bool view_has_stride = false, view_has_target = false;
  bool usable = false;  // its data can be read (otherwise the asset's own checks said why)
};

// The asset around the extension: lint's checked raw JSON, or tinygltf's model.
class ExtensionHost {
 public:
  virtual ~ExtensionHost() = default;
  virtual size_t node_count() const = 0;
  virtual int64_t node_mesh(int64_t node) const = 0;  // -1 when absent or invalid
  virtual int64_t node_skin(int64_t node) const = 0;
  virtual bool node_has(int64_t node, const char* key) const = 0;  // the node's JSON has the key
  virtual size_t skin_count() const = 0;
  virtual const std::vector<int64_t>* skin_joints(int64_t skin) const = 0;  // nullptr when unknown
  virtual int64_t mesh_vertex_count(int64_t mesh) const = 0;                // sum of POSITION counts, -1 when unknown
  virtual bool mesh_not_triangles(int64_t mesh) const = 0;                  // some primitive is not TRIANGLES/STRIP/FAN
  virtual size_t accessor_count() const = 0;
  virtual const ExtensionAccessor* accessor(int64_t index) const = 0;  // nullptr when out of range
  virtual bool read_uints(int64_t index, std::vector<uint32_t>& out) const = 0;
  virtual bool read_doubles(int64_t index, std::vector<double>& out) const = 0;
  // True when the JSON's numbers (float32 range) and the FLOAT accessors (NaN/Infinity) were already
  // checked and reported (lint); the reader reports them otherwise.
  virtual bool numbers_prechecked() const = 0;
};

struct ExtensionRead {
  TorqueModel model;  // every array that could be read (float32 data as stored)
  // Parts that passed every rule, so later checks can rely on them without re-checking.
  bool header_ok = false;      // version, formulation, placement, skin, torque, features, blend
  bool weld_ok = false;        // vertexCount, weldMap, representatives
  bool surface_ok = false;     // weld, rest positions, triangles
  bool poisson_ok = false;     // free set, active set, areas, incidence
  bool factor_ok = false;      // size, permutation, compressed columns, positive pivots
  bool predictors_ok = false;  // rest frames, predictors, frames
  bool all_ok() const { return header_ok && surface_ok && poisson_ok && factor_ok && predictors_ok; }
};

// Reads the extension object `ext` of node `node`, found at JSON pointer `pointer`.
ExtensionRead read_extension(const nlohmann::json& ext, const std::string& pointer, int64_t node, const ExtensionHost& host,
                             IssueSink& sink);

// Two of its stages, on a model whose surface and poisson parts are valid: each active triangle's
// area (TSK_AREA_MISMATCH) and rest frame inverse (TSK_REST_FRAME_MISMATCH) against restPositions.
// `pointer`: of the extension object.
void check_areas_against_rest(const TorqueModel& m, const std::string& pointer, IssueSink& sink);
void check_frames_against_rest(const TorqueModel& m, const std::string& pointer, IssueSink& sink);

}  // namespace tsk
