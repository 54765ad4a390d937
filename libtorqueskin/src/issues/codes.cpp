#include "issues/codes.h"

#include <cctype>

namespace tsk::lint {

namespace {
constexpr Severity E = Severity::Error, W = Severity::Warning, I = Severity::Info;
const char* kRefit = "Fit again with `torqueskin fit`; do not edit the extension's data by hand";
}  // namespace

const char* severity_name(Severity s) {
  switch (s) {
    case Severity::Error: return "error";
    case Severity::Warning: return "warning";
    case Severity::Info: return "info";
    case Severity::Hint: return "hint";
  }
  return "error";
}

bool parse_severity(const std::string& text, Severity& out) {
  std::string t;
  for (char c : text) t.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  if (t == "error" || t == "0")
    out = Severity::Error;
  else if (t == "warning" || t == "1")
    out = Severity::Warning;
  else if (t == "info" || t == "information" || t == "2")
    out = Severity::Info;
  else if (t == "hint" || t == "3")
    out = Severity::Hint;
  else
    return false;
  return true;
}

const std::vector<CodeInfo>& code_table() {
  static const std::vector<CodeInfo> table = {
      // GLB container (Khronos GlbError). Reported with a byte `offset`.
      {"GLB_INVALID_MAGIC", E, "The file does not start with the GLB magic \"glTF\" (or a .glb is not binary glTF).",
       "Write the file as GLB, or name a JSON glTF .gltf"},
      {"GLB_INVALID_VERSION", E, "The GLB header's version is not 2.", "Re-export as glTF 2.0 GLB"},
      {"GLB_UNEXPECTED_END_OF_HEADER", E, "The file ends inside the 12-byte GLB header.", "The file is truncated: copy or export it again"},
      {"GLB_LENGTH_TOO_SMALL", E, "The header's total length is smaller than a header and one chunk.",
       "The header is corrupt: export the file again"},
      {"GLB_LENGTH_MISMATCH", E, "The header's total length differs from the file size.",
       "The file is truncated or has trailing bytes: export it again"},
      {"GLB_UNEXPECTED_END_OF_CHUNK_HEADER", E, "The file ends inside a chunk header (or has no JSON chunk).",
       "The file is truncated: export it again"},
      {"GLB_UNEXPECTED_END_OF_CHUNK_DATA", E, "A chunk's length runs past the end of the file.", "The file is truncated: export it again"},
      {"GLB_CHUNK_TOO_BIG", E, "A chunk's length runs past the header's total length.", "Fix the chunk or total length (export again)"},
      {"GLB_CHUNK_LENGTH_UNALIGNED", E, "A chunk's length is not a multiple of 4.", "Pad the chunk (JSON with spaces, BIN with zeros)"},
      {"GLB_UNEXPECTED_FIRST_CHUNK", E, "The first chunk is not the JSON chunk.", "Write the JSON chunk first"},
      {"GLB_DUPLICATE_CHUNK", E, "A second JSON or BIN chunk.", "Keep one JSON and at most one BIN chunk"},
      {"GLB_EMPTY_CHUNK", E, "The JSON chunk has zero length.", "Export the file again"},
      {"GLB_UNEXPECTED_BIN_CHUNK", E, "The BIN chunk is not the second chunk.", "Write the BIN chunk right after the JSON chunk"},
      {"GLB_UNKNOWN_CHUNK_TYPE", W, "A chunk of a type glTF 2.0 does not define (it is skipped).",
       "Remove the chunk unless a tool of yours needs it"},
      // JSON and schema (Khronos SchemaError / SemanticError).
      {"INVALID_JSON", E, "The JSON does not parse (the message gives line and column).", "Fix the JSON syntax at that line and column"},
      {"TYPE_MISMATCH", E, "A property has the wrong JSON type (e.g. a string \"NaN\" where a number belongs).",
       "Write the type the glTF or extension schema requires"},
      {"UNDEFINED_PROPERTY", E, "A required property is missing.", "Add the property (a fitted asset always has it: fit again)"},
      {"VALUE_NOT_IN_RANGE", E, "A number is outside the range the schema allows.", "Write a value in range"},
      {"VALUE_NOT_IN_LIST", W, "An enumerated value (componentType, type, ...) is not one glTF defines.",
       "Use one of the values the glTF specification lists"},
      {"INTEGER_WRITTEN_AS_FLOAT", E, "An integer property is written with a fractional part (2.0 or 2.5); glTF loaders read it as absent.",
       "Write integers without a decimal point"},
      {"ARRAY_LENGTH_NOT_IN_LIST", E, "An array has a length the schema does not allow (e.g. a quaternion that is not 4 numbers).",
       "Write an array of the required length"},
      {"DUPLICATE_ELEMENTS", E, "An array that must hold distinct values repeats one.", "Remove the duplicate"},
      {"EMPTY_ENTITY", E, "An array or object that must not be empty is empty.", "Fill it or remove it"},
      {"UNKNOWN_ASSET_MAJOR_VERSION", E, "asset.version is not 2.x.", "Export as glTF 2.0"},
      {"UNRESOLVED_REFERENCE", E, "An index names an object (node, mesh, accessor, bufferView, ...) that does not exist.",
       "Point the index at an existing object"},
      {"UNDECLARED_EXTENSION", E, "An extension is used but not listed in extensionsUsed.", "Add its name to extensionsUsed"},
      {"UNEXPECTED_EXTENSION_OBJECT", E, "TSK_torque_skinning sits somewhere other than a node's extensions.",
       "Put the extension object on the skinned mesh node"},
      // Buffers and accessors (Khronos LinkError / DataError / IoError).
      {"FILE_NOT_FOUND", E, "An external buffer file cannot be read.", "Put the .bin file beside the .gltf, or write a .glb"},
      {"INVALID_URI", E, "A buffer URI is malformed (bad data URI or base64).", "Write a valid relative path or base64 data URI"},
      {"NON_RELATIVE_URI", W, "A buffer or image URI is absolute or has a scheme; the lint does not follow it.",
       "Use a path relative to the .gltf"},
      {"TSK_URI_OUTSIDE_ASSET", E,
       "A buffer or image URI is absolute, has a scheme, or leads out of the glTF's folder (`..`, a symbolic link): no torqueskin "
       "command reads or passes on such a reference.",
       "Put the file beside the .gltf (or embed it); for trusted input pass --allow-external-uris"},
      {"BUFFER_DATA_URI_MIME_TYPE_INVALID", E, "A buffer data URI's MIME type is not application/octet-stream or application/gltf-buffer.",
       "Use data:application/octet-stream;base64,..."},
      {"BUFFER_MISSING_GLB_DATA", E, "A buffer without uri refers to a GLB BIN chunk that is not there.",
       "Write the BIN chunk, or give the buffer a uri"},
      {"BUFFER_NON_FIRST_GLB", E, "A buffer other than the first has no uri (only buffer 0 can be the GLB BIN chunk).",
       "Give the buffer a uri or merge it into buffer 0"},
      {"BUFFER_EMBEDDED_BYTELENGTH_MISMATCH", E, "A data URI holds a different number of bytes than the buffer's byteLength.",
       "Fix byteLength or the data"},
      {"BUFFER_EXTERNAL_BYTELENGTH_MISMATCH", E, "A buffer's file or BIN chunk is shorter than its byteLength.",
       "The data is truncated: export again"},
      {"BUFFER_GLB_CHUNK_TOO_BIG", W, "The BIN chunk is more than 3 bytes longer than buffer 0's byteLength.",
       "Trim the BIN chunk or fix byteLength"},
      {"BUFFER_VIEW_TOO_LONG", E, "A bufferView runs past the end of its buffer.", "Fix the view's byteOffset/byteLength"},
      {"ACCESSOR_TOO_LONG", E, "An accessor runs past the end of its bufferView.",
       "Fix the accessor's count or byteOffset, or the view's byteLength"},
      {"ACCESSOR_OFFSET_ALIGNMENT", E, "An accessor's byteOffset is not a multiple of its component size.",
       "Align the accessor's byteOffset"},
      {"ACCESSOR_TOTAL_OFFSET_ALIGNMENT", E, "bufferView.byteOffset + accessor.byteOffset is not a multiple of the component size.",
       "Align the view or the accessor"},
      {"ACCESSOR_SMALL_BYTESTRIDE", E, "The bufferView's byteStride is smaller than one element.",
       "Use a byteStride of at least the element size"},
      {"ACCESSOR_NORMALIZED_INVALID", E, "A float or 32-bit integer accessor is marked normalized.", "Remove `normalized`"},
      {"ACCESSOR_INVALID_FLOAT", E, "A float accessor holds NaN or Infinity.",
       "Find where the value came from; a fitted asset never holds one: fit again"},
      {"ACCESSOR_INDEX_OOB", E, "A primitive's index names a vertex past the end of its attributes.", "Fix the index data"},
      {"ACCESSOR_SPARSE_INDEX_OOB", E, "A sparse accessor's index is past the accessor's count.", "Fix the sparse indices"},
      {"ACCESSOR_SPARSE_COUNT_OUT_OF_RANGE", E, "A sparse accessor overrides more elements than it has.", "Fix sparse.count"},
      // Meshes, nodes, skins.
      {"MESH_PRIMITIVE_NO_POSITION", W, "A primitive has no POSITION attribute.", "Give every primitive of the skinned mesh a POSITION"},
      {"MESH_PRIMITIVE_ATTRIBUTES_ACCESSOR_INVALID_FORMAT", E,
       "A POSITION / JOINTS_n / WEIGHTS_n accessor has a type or componentType glTF does not allow for it.",
       "POSITION: FLOAT VEC3; JOINTS_n: UNSIGNED_BYTE/SHORT VEC4; WEIGHTS_n: FLOAT (or normalized UNSIGNED_BYTE/SHORT) VEC4"},
      {"MESH_PRIMITIVE_INDICES_ACCESSOR_INVALID_FORMAT", E, "A primitive's indices accessor is not an UNSIGNED_BYTE/SHORT/INT SCALAR.",
       "Write the indices as unsigned integer scalars"},
      {"MESH_PRIMITIVE_UNEQUAL_ACCESSOR_COUNT", E, "Attributes of one primitive have different counts.",
       "Give every attribute one element per vertex"},
      {"MESH_PRIMITIVE_JOINTS_WEIGHTS_MISMATCH", E, "JOINTS_n without WEIGHTS_n (or the reverse).",
       "Write JOINTS_n and WEIGHTS_n in pairs"},
      {"MESH_PRIMITIVE_MORPH_TARGET_INVALID_ATTRIBUTE_COUNT", E, "A morph target's POSITION count differs from the primitive's.",
       "Give the target one element per vertex"},
      {"NODE_LOOP", E, "The node hierarchy has a cycle.", "Remove the child reference that closes the loop"},
      {"NODE_PARENT_OVERRIDE", E, "A node is the child of two nodes.", "Keep one parent per node"},
      {"NODE_MATRIX_TRS", E, "A node has both `matrix` and translation/rotation/scale.", "Keep one of the two forms"},
      {"NODE_ROTATION_NON_UNIT", E, "A node's rotation quaternion is not unit length.", "Normalise the quaternion"},
      {"NODE_SKINNED_MESH_WITHOUT_SKIN", W, "A node uses a mesh with JOINTS_n/WEIGHTS_n but has no skin.",
       "Give the node its skin (or drop the skin attributes)"},
      {"NODE_SKIN_WITH_NON_SKINNED_MESH", E, "A node has a skin but its mesh has no JOINTS_0/WEIGHTS_0.",
       "Add the skin attributes or remove `skin`"},
      {"SKIN_IBM_INVALID_FORMAT", E, "A skin's inverseBindMatrices accessor is not FLOAT MAT4.",
       "Write the inverse bind matrices as FLOAT MAT4"},
      {"INVALID_IBM_ACCESSOR_COUNT", E, "A skin's inverseBindMatrices count differs from its number of joints.",
       "Write one matrix per joint"},
      {"SKIN_NO_COMMON_ROOT", E, "A skin's joints do not share a common root node.", "Put all joints of the skin under one root"},
      {"ACCESSOR_JOINTS_INDEX_OOB", E, "A JOINTS_n value is not an index into the skin's joints.",
       "Fix the joint indices (or the skin's joints)"},
      {"ACCESSOR_JOINTS_INDEX_DUPLICATE", E, "A vertex names the same joint twice with non-zero weights.", "Merge the two influences"},
      {"ACCESSOR_JOINTS_USED_ZERO_WEIGHT", W, "A vertex names a non-zero joint with a zero weight.", "Set unused joint slots to 0"},
      {"ACCESSOR_WEIGHTS_NEGATIVE", E, "A skin weight is negative.", "Clamp the weights to [0, 1] and renormalise"},
      {"ACCESSOR_WEIGHTS_NON_NORMALIZED", E, "A vertex's skin weights do not sum to 1 (within the validator's float32 threshold).",
       "Renormalise the weights so they sum to 1 in float32"},
      {"TSK_IBM_NOT_INVERTIBLE", E, "An inverse bind matrix is singular (or nearly so): the bind pose cannot be recovered.",
       "Export the rig again with proper inverse bind matrices"},
      // General TSK checks.
      {"TSK_NUMBER_NOT_FLOAT32", E,
       "A JSON number is outside the float32 range (e.g. 1e39): runtimes store it as float32 and read Infinity.",
       "Write a value within +-3.4028235e38; fitted assets never hold such values: fit again"},
      {"TSK_LOAD_FAILED", E, "torqueskin's own loader rejects the asset although the checks above passed (the message is the loader's).",
       "Fix what the message names; please report a lint/loader disagreement"},
      {"TSK_CHECKS_SKIPPED", I, "The numeric checks (factor consistency, smoke evaluation) did not run because of the errors above.",
       "Fix the errors and lint again"},
      {"TSK_DRACO_INVALID", E,
       "A KHR_draco_mesh_compression primitive that the loader cannot decode safely: bad bufferView, a bitstream that does not decode, or "
       "an attribute id it lacks.",
       "Re-encode the mesh with a current Draco encoder (or export it uncompressed)"},
      {"TSK_DRACO_NOT_CHECKED", I, "A primitive is Draco-compressed: its vertex data was not checked byte by byte (the loader decodes it).",
       "None needed; lint the uncompressed asset for a full check"},
      {"TSK_MESHOPT_INVALID", E,
       "An EXT_meshopt_compression bufferView that the loaders cannot decode: it breaks the extension's rules (mode, filter, "
       "byteStride, count x byteStride = byteLength), its compressed bytes are not there, its bitstream does not decode, or a plain "
       "view reads a fallback buffer that has no data.",
       "Compress the asset again with a current encoder (gltfpack -cc, gltf-transform meshopt) or export it uncompressed"},
      // The extension: placement and schema.
      {"TSK_EXTENSION_MISSING", E, "No node carries TSK_torque_skinning: this is not a fitted asset.",
       "Run `torqueskin fit` (use --override TSK_EXTENSION_MISSING=info to lint plain rigs)"},
      {"TSK_EXTENSION_MULTIPLE", W, "Several nodes carry TSK_torque_skinning; torqueskin's commands read an asset with exactly one.",
       "Keep one fitted mesh per asset"},
      {"TSK_EXTENSION_REQUIRED", W,
       "TSK_torque_skinning is listed in extensionsRequired, so other loaders refuse the file although the plain skin is a valid fallback.",
       "Remove it from extensionsRequired (keep it in extensionsUsed)"},
      {"TSK_NOT_ON_SKINNED_MESH", E, "The extension sits on a node without a mesh or without a skin.",
       "Put it on the skinned mesh node it was fitted for: fit again"},
      {"TSK_MESH_NOT_TRIANGLES", E, "The fitted mesh has a primitive that is not triangles (strip/fan count as triangles).",
       "Only triangle meshes can carry the extension"},
      {"TSK_VERSION_UNSUPPORTED", E, "The extension's layout version is not one this torqueskin reads (it reads versions 1 and 2).",
       "Use the torqueskin that wrote the file, or fit again"},
      {"TSK_FORMULATION_UNSUPPORTED", E, "formulation is not \"lbs-relative\", \"rest\", \"rest-linear\" or \"paper\".", kRefit},
      {"TSK_UNKNOWN_PROPERTY", I, "A property layout version 1 does not define; readers ignore it.",
       "None needed, unless it is a misspelt required property"},
      {"TSK_SKIN_MISMATCH", E, "The extension's skin is not the node's skin.", "The rig was edited after fitting: fit again"},
      {"TSK_TORQUE_RANGE_EMPTY", E, "torque.min is not smaller than torque.max: the normalised torque is undefined.",
       "Fit with examples at two or more distinct torques"},
      {"TSK_CHANNELS_NEED_REST_LINEAR", E,
       "A layout version 2 model (several torque channels) has a formulation other than \"rest-linear\", the only one whose rows combine.",
       kRefit},
      {"TSK_CHANNEL_JOINT_DUPLICATE", E, "Two torque channels act on the same joint.",
       "Give each joint one channel in the manifest and fit again"},
      {"TSK_TORQUE_JOINT_NOT_IN_SKIN", E, "torque.joint is not a joint of the skin.",
       "Name the torque joint in the manifest as one of the skin's joints and fit again"},
      {"TSK_TORQUE_VALUE_RANGE", E, "A torque object's current `value` is outside its [min, max].",
       "Set value inside the trained range, or remove it (it defaults to min)"},
      {"TSK_ANIMATION_CHANNEL_INVALID", E, "An animation or channel is malformed, or a channel's target node does not exist.",
       "Export the animation again"},
      {"TSK_ANIMATION_CHANNEL_DUPLICATE", E, "Two channels of one animation animate the same node property or torque channel.",
       "Keep one channel per property and clip"},
      {"TSK_ANIMATION_MATRIX_NODE", E, "A channel animates a node given by `matrix`; glTF allows animating only TRS nodes.",
       "Store the node's transform as translation/rotation/scale"},
      {"TSK_ANIMATION_POINTER_TARGET", E,
       "A KHR_animation_pointer pointer into TSK_torque_skinning is not one of its two forms, or names a node or torque channel that does "
       "not exist or does not carry the extension.",
       "Point at /nodes/N/extensions/TSK_torque_skinning/torque/value (layout 1) or .../torques/K/value (layout 2) of the node carrying "
       "the model"},
      {"TSK_ANIMATION_SAMPLER_INVALID", E,
       "A sampler's interpolation is not STEP, LINEAR or CUBICSPLINE, or its input/output accessor cannot be read.",
       "Export the animation again"},
      {"TSK_ANIMATION_INPUT_INVALID", E,
       "A sampler's key times are not FLOAT SCALAR, not finite or not strictly increasing (CUBICSPLINE: fewer than 2).",
       "Export the animation again with increasing key times"},
      {"TSK_ANIMATION_OUTPUT_INVALID", E,
       "A sampler's values have the wrong type or count for the property and interpolation, are not finite, or a rotation key is zero.",
       "Export the animation again"},
      {"TSK_ANIMATION_TORQUE_OUTPUT", E, "A torque channel's sampler output is not FLOAT SCALAR (not normalized).",
       "Store the torque keys as FLOAT SCALAR in the model's unit"},
      {"TSK_ANIMATION_TORQUE_RANGE", E, "A torque key is outside its channel's trained [min, max].",
       "Keep the torque keys inside the range the model was fitted on, or fit with heavier examples"},
      {"TSK_ANIMATION_POINTER_DECLARATION", W,
       "Channels use KHR_animation_pointer but extensionsUsed does not list it, or extensionsRequired does.",
       "List KHR_animation_pointer in extensionsUsed only, so viewers without it still play the joints"},
      {"TSK_ANIMATION_MORPH_WEIGHTS", E,
       "A clip animates the morph weights of the node carrying the model (or of its mesh): the fitted rest shape would change.",
       "Bake the morph weights into the mesh and fit again, or remove the weights track"},
      {"TSK_FEATURE_JOINT_NOT_IN_SKIN", E, "A feature joint is not a joint of the skin.", kRefit},
      {"TSK_ARRAY_LENGTH_INVALID", E,
       "An array's length is not the one the layout requires (blend coefficients 1..4, restRotations as long as joints, ...).", kRefit},
      {"TSK_FEATURE_COUNT_MISMATCH", E, "predictors.featureCount is not 9 x #features.joints + 1 (quadratic terms).", kRefit},
      {"TSK_FEATURE_TERMS_UNSUPPORTED", E, "features.terms is not \"quadratic\", the only feature layout of version 1.",
       "Use the torqueskin that wrote the file, or fit again"},
      {"TSK_QUATERNION_NOT_UNIT", E,
       "A feature rest rotation is not a unit quaternion (|q| - 1 > 1e-5) or has a component outside [-1, 1].", kRefit},
      // The extension's accessors and their contents.
      {"TSK_ACCESSOR_INVALID_FORMAT", E,
       "An accessor the extension names has the wrong componentType or type, is normalized or sparse, or its bufferView has byteStride or "
       "target.",
       kRefit},
      {"TSK_ACCESSOR_COUNT_MISMATCH", E,
       "An accessor the extension names has a count that does not follow from the rest of the data (e.g. one off).", kRefit},
      {"TSK_INDEX_OUT_OF_RANGE", E,
       "An index stored in an extension accessor is out of range (welded vertex, triangle, glTF vertex, frame, ...).", kRefit},
      {"TSK_NOT_ASCENDING", E, "An index list the layout requires strictly ascending is not.", kRefit},
      {"TSK_WELD_INCONSISTENT", E,
       "weldMap and representatives disagree (a representative is not welded to its own vertex, or a welded vertex has none).", kRefit},
      {"TSK_WELD_POSITION_MISMATCH", E,
       "glTF vertices welded together lie further apart than 1e-6 x the bind bounding-box diagonal: the mesh was edited after fitting.",
       "Fit again on the edited mesh"},
      {"TSK_TRIANGLES_MISMATCH", E,
       "The mesh's triangles, welded, are not the extension's triangles: the mesh's indices were edited after fitting.",
       "Fit again on the edited mesh"},
      {"TSK_TRIANGLE_DEGENERATE", E, "A welded triangle repeats a corner.", kRefit},
      {"TSK_ACTIVE_SET_MISMATCH", E, "activeTriangles is not exactly the triangles with a free corner.", kRefit},
      {"TSK_INCIDENCE_INVALID", E,
       "The incidence lists (offsets, triangles, corners) are malformed or do not match the triangles at each free vertex.", kRefit},
      {"TSK_AREA_INVALID", E, "An active triangle's area is zero, negative or not finite.", kRefit},
      {"TSK_AREA_MISMATCH", E, "An area differs from the rest triangle's area computed from restPositions by more than 1e-5 relative.",
       kRefit},
      {"TSK_REST_FRAME_MISMATCH", E, "A restFrameInverses matrix is not the inverse of the rest frame built from restPositions.", kRefit},
      {"TSK_FRAMES_IGNORED", I, "predictors.frames is present although the formulation is not paper (it is ignored).", "None needed"},
      // The factor.
      {"TSK_FACTOR_SIZE_MISMATCH", E, "poisson.factor.size is not the number of free vertices.", kRefit},
      {"TSK_FACTOR_PERMUTATION_INVALID", E, "factor.permutation is not a permutation of 0..size-1.", kRefit},
      {"TSK_FACTOR_STRUCTURE_INVALID", E,
       "The factor is not a valid compressed-column lower-triangular matrix (pointers, diagonal first, ascending rows).", kRefit},
      {"TSK_FACTOR_PIVOT_NOT_POSITIVE", E, "A diagonal entry (pivot) of the factor is not positive.", kRefit},
      {"TSK_FACTOR_MISMATCH", E,
       "L*L^T differs from P*L_ff*P^T rebuilt from restPositions, areas, triangles and the free set beyond float32 rounding.", kRefit},
      // Evaluation.
      {"TSK_REST_POSITIONS_MISMATCH", E,
       "restPositions is not the mesh skinned at the rest pose (the rig or its rest pose changed after fitting).",
       "Fit again on the current rig"},
      {"TSK_REST_SHAPE_NOT_REPRODUCED", E,
       "Evaluating at the rest pose and the minimum torque does not give back restPositions within the tolerance.", kRefit},
      {"TSK_EVALUATION_FAILED", E, "The CPU evaluator throws or produces non-finite positions.", kRefit},
  };
  return table;
}

const CodeInfo* find_code(const std::string& code) {
  for (const CodeInfo& c : code_table())
    if (code == c.code) return &c;
  return nullptr;
}

}  // namespace tsk::lint
