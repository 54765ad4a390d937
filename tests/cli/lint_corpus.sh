#!/usr/bin/env bash
# `torqueskin lint` on a corpus of broken assets: make_lint_corpus.py damages one valid fitted arm in
# every way the lint checks (container, JSON, accessors, core skin, the extension and its numbers);
# each must give its code and exit status below, and none may crash or hang (20 s each). Then the
# exit-2 cases (unreadable file, bad arguments) and the report's shape.
# Usage: lint_corpus.sh TORQUESKIN_BINARY SOURCE_DIR SCRATCH_DIR
set -uo pipefail

# shellcheck source=cli_test_common.sh
source "${BASH_SOURCE%/*}/cli_test_common.sh"

# The valid asset: the shipped arm sample when there is one, else a freshly synthesised one.
if [ -f "$src/samples/arm/manifest.json" ]; then
  manifest="$src/samples/arm/manifest.json"
else
  "$bin" --quiet synth arm -o "$scratch/arm" || { echo "FAIL: synth arm" >&2; exit 1; }
  manifest="$scratch/arm/manifest.json"
fi
"$bin" --quiet fit "$manifest" -o "$scratch/valid.glb" || { echo "FAIL: fit" >&2; exit 1; }
if ! "$bin" lint "$scratch/valid.glb" > "$scratch/valid.txt"; then
  echo "FAIL: the valid fit does not lint clean:" >&2
  cat "$scratch/valid.txt" >&2
  exit 1
fi
make_corpus make_lint_corpus.py

# case | exit status | code that must appear (!CODE: must not) | extra lint arguments
expectations=$(cat <<'EOF'
glb_empty_file.glb|1|GLB_UNEXPECTED_END_OF_HEADER|
glb_truncated_header.glb|1|GLB_UNEXPECTED_END_OF_HEADER|
glb_bad_magic.glb|1|GLB_INVALID_MAGIC|
glb_bad_version.glb|1|GLB_INVALID_VERSION|
glb_length_mismatch.glb|1|GLB_LENGTH_MISMATCH|
glb_truncated_half.glb|1|GLB_UNEXPECTED_END_OF_CHUNK_DATA|
glb_chunk_unaligned.glb|1|GLB_CHUNK_LENGTH_UNALIGNED|
glb_bin_first.glb|1|GLB_UNEXPECTED_FIRST_CHUNK|
glb_missing_bin.glb|1|BUFFER_MISSING_GLB_DATA|
glb_unknown_chunk.glb|0|GLB_UNKNOWN_CHUNK_TYPE|
glb_unknown_chunk.glb|1|GLB_UNKNOWN_CHUNK_TYPE|--fail-on warning
json_syntax_error.glb|1|INVALID_JSON|
json_bare_nan.glb|1|INVALID_JSON|
json_number_overflow.glb|1|INVALID_JSON|
json_too_deep.glb|1|INVALID_JSON|
json_not_json.gltf|1|INVALID_JSON|
json_root_array.gltf|1|TYPE_MISMATCH|
json_string_nan.glb|1|TYPE_MISMATCH|
json_number_1e39.glb|1|TSK_NUMBER_NOT_FLOAT32|
json_integer_as_float.glb|1|INTEGER_WRITTEN_AS_FLOAT|
buffer_longer_than_bin.glb|1|BUFFER_EXTERNAL_BYTELENGTH_MISMATCH|
view_past_buffer.glb|1|BUFFER_VIEW_TOO_LONG|
accessor_past_view.glb|1|ACCESSOR_TOO_LONG|
accessor_misaligned.glb|1|ACCESSOR_OFFSET_ALIGNMENT|
accessor_invalid_component_type.glb|1|TSK_ACCESSOR_INVALID_FORMAT|
accessor_normalized_uint.glb|1|ACCESSOR_NORMALIZED_INVALID|
gltf_missing_bin.gltf|1|FILE_NOT_FOUND|
gltf_bad_data_uri.gltf|1|INVALID_URI|
core_joints_index_oob.glb|1|ACCESSOR_JOINTS_INDEX_OOB|
core_joints_duplicate.glb|1|ACCESSOR_JOINTS_INDEX_DUPLICATE|
core_weights_negative.glb|1|ACCESSOR_WEIGHTS_NEGATIVE|
core_weights_not_normalized.glb|1|ACCESSOR_WEIGHTS_NON_NORMALIZED|
core_weights_not_normalized.glb|0|ACCESSOR_WEIGHTS_NON_NORMALIZED|--override ACCESSOR_WEIGHTS_NON_NORMALIZED=warning
core_weights_not_normalized.glb|0|!ACCESSOR_WEIGHTS_NON_NORMALIZED|--ignore ACCESSOR_WEIGHTS_NON_NORMALIZED,TSK_CHECKS_SKIPPED
core_position_nan.glb|1|ACCESSOR_INVALID_FLOAT|
core_indices_oob.glb|1|ACCESSOR_INDEX_OOB|
core_ibm_wrong_format.glb|1|SKIN_IBM_INVALID_FORMAT|
core_ibm_wrong_count.glb|1|INVALID_IBM_ACCESSOR_COUNT|
core_ibm_singular.glb|1|TSK_IBM_NOT_INVERTIBLE|
core_skinned_mesh_without_skin.glb|1|NODE_SKINNED_MESH_WITHOUT_SKIN|
core_node_loop.glb|1|NODE_LOOP|
core_node_two_parents.glb|1|NODE_PARENT_OVERRIDE|
ext_missing.glb|1|TSK_EXTENSION_MISSING|
ext_missing.glb|0|TSK_EXTENSION_MISSING|--override TSK_EXTENSION_MISSING=info
ext_undeclared.glb|1|UNDECLARED_EXTENSION|
ext_required.glb|0|TSK_EXTENSION_REQUIRED|
ext_required.glb|1|TSK_EXTENSION_REQUIRED|--fail-on warning
ext_misplaced.glb|1|UNEXPECTED_EXTENSION_OBJECT|
ext_not_object.glb|1|TYPE_MISMATCH|
ext_unknown_property.glb|0|TSK_UNKNOWN_PROPERTY|
ext_version_3.glb|1|TSK_VERSION_UNSUPPORTED|
ext_version_2_without_torques.glb|1|UNDEFINED_PROPERTY|
ext_formulation_unknown.glb|1|TSK_FORMULATION_UNSUPPORTED|
ext_terms_unknown.glb|1|TSK_FEATURE_TERMS_UNSUPPORTED|
ext_deleted_surface.glb|1|UNDEFINED_PROPERTY|
ext_deleted_factor.glb|1|UNDEFINED_PROPERTY|
ext_deleted_torque_min.glb|1|UNDEFINED_PROPERTY|
ext_deleted_weld_map.glb|1|UNDEFINED_PROPERTY|
ext_paper_without_frames.glb|1|UNDEFINED_PROPERTY|
ext_skin_unresolved.glb|1|UNRESOLVED_REFERENCE|
ext_skin_mismatch.glb|1|TSK_SKIN_MISMATCH|
ext_torque_range_empty.glb|1|TSK_TORQUE_RANGE_EMPTY|
ext_torque_joint_not_in_skin.glb|1|TSK_TORQUE_JOINT_NOT_IN_SKIN|
ext_torque_joint_out_of_range.glb|1|UNRESOLVED_REFERENCE|
ext_quaternion_not_unit.glb|1|TSK_QUATERNION_NOT_UNIT|
ext_quaternion_three_numbers.glb|1|ARRAY_LENGTH_NOT_IN_LIST|
ext_feature_joint_duplicate.glb|1|DUPLICATE_ELEMENTS|
ext_feature_count_wrong.glb|1|TSK_FEATURE_COUNT_MISMATCH|
ext_blend_five_coefficients.glb|1|TSK_ARRAY_LENGTH_INVALID|
acc_weld_map_count_minus_one.glb|1|TSK_ACCESSOR_COUNT_MISMATCH|
acc_areas_count_minus_one.glb|1|TSK_ACCESSOR_COUNT_MISMATCH|
acc_predictors_count_minus_one.glb|1|TSK_ACCESSOR_COUNT_MISMATCH|
acc_weld_map_wrong_component_type.glb|1|TSK_ACCESSOR_INVALID_FORMAT|
acc_rest_positions_scalar.glb|1|TSK_ACCESSOR_INVALID_FORMAT|
acc_areas_sparse.glb|1|TSK_ACCESSOR_INVALID_FORMAT|
acc_weld_map_unresolved.glb|1|UNRESOLVED_REFERENCE|
acc_predictor_inf.glb|1|ACCESSOR_INVALID_FLOAT|
acc_view_with_stride.glb|1|TSK_ACCESSOR_INVALID_FORMAT|
data_weld_map_out_of_range.glb|1|TSK_INDEX_OUT_OF_RANGE|
data_representative_wrong.glb|1|TSK_WELD_INCONSISTENT|
data_weld_position_moved.glb|1|TSK_WELD_POSITION_MISMATCH|
data_triangle_out_of_range.glb|1|TSK_INDEX_OUT_OF_RANGE|
data_triangle_degenerate.glb|1|TSK_TRIANGLE_DEGENERATE|
data_free_not_ascending.glb|1|TSK_NOT_ASCENDING|
data_active_set_mismatch.glb|1|TSK_ACTIVE_SET_MISMATCH|
data_area_zero.glb|1|TSK_AREA_INVALID|
data_area_scaled.glb|1|TSK_AREA_MISMATCH|
data_incidence_offsets_decrease.glb|1|TSK_INCIDENCE_INVALID|
data_incidence_corner_3.glb|1|TSK_INCIDENCE_INVALID|
data_rest_frame_scaled.glb|1|TSK_REST_FRAME_MISMATCH|
data_rest_position_moved.glb|1|TSK_REST_POSITIONS_MISMATCH|
data_predictors_scaled.glb|1|TSK_REST_SHAPE_NOT_REPRODUCED|
factor_size_wrong.glb|1|TSK_FACTOR_SIZE_MISMATCH|
factor_permutation_repeats.glb|1|TSK_FACTOR_PERMUTATION_INVALID|
factor_column_pointers_flat.glb|1|TSK_FACTOR_STRUCTURE_INVALID|
factor_pivot_negative.glb|1|TSK_FACTOR_PIVOT_NOT_POSITIVE|
factor_row_not_ascending.glb|1|TSK_FACTOR_STRUCTURE_INVALID|
factor_value_perturbed.glb|1|TSK_FACTOR_MISMATCH|
anim_valid.glb|0|!TSK_ANIMATION_POINTER_TARGET|--fail-on warning
anim_pointer_channel_missing.glb|1|TSK_ANIMATION_POINTER_TARGET|
anim_pointer_not_a_form.glb|1|TSK_ANIMATION_POINTER_TARGET|
anim_pointer_node_without_extension.glb|1|TSK_ANIMATION_POINTER_TARGET|
anim_torque_output_vec3.glb|1|TSK_ANIMATION_TORQUE_OUTPUT|
anim_torque_out_of_range.glb|1|TSK_ANIMATION_TORQUE_RANGE|
anim_torque_nan.glb|1|ACCESSOR_INVALID_FLOAT|
anim_torque_nan.glb|1|TSK_ANIMATION_OUTPUT_INVALID|
anim_times_not_increasing.glb|1|TSK_ANIMATION_INPUT_INVALID|
anim_channel_duplicate.glb|1|TSK_ANIMATION_CHANNEL_DUPLICATE|
anim_morph_weights.glb|1|TSK_ANIMATION_MORPH_WEIGHTS|
ext_torque_value_out_of_range.glb|1|TSK_TORQUE_VALUE_RANGE|
anim_pointer_required.glb|0|TSK_ANIMATION_POINTER_DECLARATION|
anim_pointer_required.glb|1|TSK_ANIMATION_POINTER_DECLARATION|--fail-on warning
anim_pointer_undeclared.glb|0|TSK_ANIMATION_POINTER_DECLARATION|
EOF
)

while IFS='|' read -r name want_rc code args; do
  [ -z "$name" ] && continue
  file="$scratch/corpus/$name"
  if [ ! -f "$file" ]; then
    fail "$name: not written by make_lint_corpus.py"
    continue
  fi
  # shellcheck disable=SC2086
  out=$(timeout 20 "$bin" lint $args "$file" 2>&1)
  rc=$?
  checked=$((checked + 1))
  if [ "$rc" -ge 124 ]; then
    fail "$name: lint crashed or hung (exit $rc)"
    echo "$out" | tail -5 >&2
    continue
  fi
  [ "$rc" = "$want_rc" ] || fail "$name ${args:+($args) }: exit $rc, expected $want_rc"
  if [ "${code#!}" != "$code" ]; then
    grep -q " ${code#!} " <<< "$out" && fail "$name ${args:+($args) }: ${code#!} reported although it should not be"
  else
    grep -q " $code " <<< "$out" || { fail "$name ${args:+($args) }: $code not reported"; echo "$out" | head -8 >&2; }
  fi
done <<< "$expectations"

# The animation cases: lint and the loader agree (lint error <=> load refuses; `inspect` does not
# load the model, `pose` does).
for f in "$scratch"/corpus/anim_*.glb "$scratch"/corpus/ext_torque_value_out_of_range.glb; do
  name=$(basename "$f")
  "$bin" lint "$f" > /dev/null 2>&1
  lint_rc=$?
  timeout 20 "$bin" -q pose "$f" --pose "$scratch/valid.glb" --torque 0 -o "$scratch/agree.glb" > /dev/null 2> "$scratch/agree.txt"
  pose_rc=$?
  checked=$((checked + 1))
  if [ "$lint_rc" = 0 ] && [ "$pose_rc" != 0 ]; then fail "$name: lint passes but the loader refuses: $(cat "$scratch/agree.txt")"; fi
  if [ "$lint_rc" != 0 ] && [ "$pose_rc" != 1 ]; then fail "$name: lint reports an error but pose exits $pose_rc"; fi
done

# Every generated case has an expectation, and the corpus is big enough.
while read -r name; do
  grep -q "^$name|" <<< "$expectations" || fail "$name: generated but has no expectation in lint_corpus.sh"
done < "$scratch/cases.txt"
cases=$(wc -l < "$scratch/cases.txt")
[ "$cases" -ge 40 ] || fail "only $cases corpus cases (at least 40 wanted)"

# Exit 2: could not run.
"$bin" lint "$scratch/does-not-exist.glb" > /dev/null 2>&1; [ $? = 2 ] || fail "a missing file must exit 2"
mkdir -p "$scratch/dir.glb"
"$bin" lint "$scratch/dir.glb" > /dev/null 2>&1; [ $? = 2 ] || fail "a directory must exit 2"
"$bin" lint --only NO_SUCH_CODE "$scratch/valid.glb" > /dev/null 2>&1; [ $? = 2 ] || fail "an unknown code must exit 2"
"$bin" lint --override TSK_FACTOR_MISMATCH=fatal "$scratch/valid.glb" > /dev/null 2>&1; [ $? = 2 ] || fail "a bad severity must exit 2"
"$bin" lint --format yaml "$scratch/valid.glb" > /dev/null 2>&1; [ $? = 2 ] || fail "a bad --format must exit 2"
"$bin" lint > /dev/null 2>&1; [ $? = 2 ] || fail "no file must exit 2"

# The report: the validator's shape, one object per file or an array, -o, --max-issues.
"$bin" lint --format json "$scratch/valid.glb" > "$scratch/one.json"; rc1=$?
"$bin" lint --format json --max-issues 1 -o "$scratch/report.json" "$scratch/valid.glb" "$scratch/corpus/core_joints_index_oob.glb" > "$scratch/two.json"; rc2=$?
[ "$rc1" = 0 ] || fail "valid.glb: exit $rc1 with --format json"
[ "$rc2" = 1 ] || fail "two files, one broken: exit $rc2, expected 1"
python3 - "$scratch/one.json" "$scratch/two.json" "$scratch/report.json" <<'PY' || status=1
import json, sys
one, two, saved = (json.load(open(p)) for p in sys.argv[1:])
def check(r, where):
    assert set(r) >= {"uri", "mimeType", "validatorVersion", "issues", "info"}, where
    i = r["issues"]
    assert set(i) == {"numErrors", "numWarnings", "numInfos", "numHints", "messages", "truncated"}, where
    for m in i["messages"]:
        assert {"code", "message", "severity"} <= set(m) and ("pointer" in m) != ("offset" in m), (where, m)
        assert m["severity"] in (0, 1, 2, 3), (where, m)
    assert sum(m["severity"] == 0 for m in i["messages"]) == i["numErrors"], where
assert isinstance(one, dict) and one["mimeType"] == "model/gltf-binary", "one file: one report object"
check(one, "valid")
assert one["issues"]["numErrors"] == 0 and one["issues"]["numWarnings"] == 0, "valid.glb has issues"
t = one["info"]["TSK_torque_skinning"]
assert t["factor"]["size"] > 0 and t["restShape"]["deviation"] <= t["restShape"]["tolerance"], t
assert isinstance(two, list) and len(two) == 2, "two files: an array of two reports"
for r in two:
    check(r, r["uri"])
assert len(two[1]["issues"]["messages"]) == 1 and two[1]["issues"]["truncated"], "--max-issues 1"
assert two[1]["issues"]["messages"][0]["pointer"].startswith("/meshes/0/primitives/0/attributes/"), two[1]["issues"]["messages"][0]
assert saved == two, "-o writes the same report"
PY

echo "lint corpus: $cases cases, $checked runs"
exit $status
