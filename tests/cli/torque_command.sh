#!/usr/bin/env bash
# `torqueskin torque` on the fitted arm's `curl_10kg` clip (docs/dynamics.md): the peak against the
# closed form of a 10 kg point mass on the forearm, the written torque track (KHR_animation_pointer,
# LINEAR, times and values), lint, the Khronos validator, replacing the track, and the bad inputs.
# Args: $1 torqueskin binary, $2 source dir, $3 scratch dir. Tools: the validator under
# SCRATCH_DIR/../npm (installed there when missing, as schema_and_validator.sh does).
set -uo pipefail
bin="$1"
src="$2"
scratch="$3"
here="$src/tests/cli"
rm -rf "$scratch"
mkdir -p "$scratch"
cd "$scratch" || exit 1
status=0
fail() {
  echo "FAIL: $*" >&2
  status=1
}

"$bin" --quiet fit "$src/samples/arm/manifest.json" --formulation lbs-relative -o fitted.glb || { echo "FAIL: fit samples/arm" >&2; exit 1; }

# glb.py: a GLB's JSON (and rewriting it with an edited JSON), for the checks below.
cat > glb.py << 'EOF'
import json, struct, sys
def read(path):
    data = open(path, 'rb').read()
    n = struct.unpack_from('<I', data, 12)[0]
    doc = json.loads(data[20:20 + n])
    b = data[20 + n:]
    binary = b[8:8 + struct.unpack_from('<I', b, 0)[0]] if b else b''
    return doc, binary
def write(path, doc, binary):
    j = json.dumps(doc).encode()
    j += b' ' * (-len(j) % 4)
    binary += b'\0' * (-len(binary) % 4)
    out = struct.pack('<III', 0x46546C67, 2, 28 + len(j) + len(binary)) + struct.pack('<II', len(j), 0x4E4F534A) + j
    out += struct.pack('<II', len(binary), 0x004E4942) + binary
    open(path, 'wb').write(out)
def floats(doc, binary, accessor):
    a = doc['accessors'][accessor]
    v = doc['bufferViews'][a['bufferView']]
    off = v.get('byteOffset', 0) + a.get('byteOffset', 0)
    return list(struct.unpack_from('<%df' % a['count'], binary, off))
EOF

# The fitted asset keeps the rig's clip.
python3 - << 'EOF' || fail "the fitted asset lacks the clip curl_10kg"
import sys; sys.path.insert(0, '.'); import glb
doc, _ = glb.read('fitted.glb')
assert [a.get('name') for a in doc.get('animations', [])] == ['curl_10kg'], doc.get('animations')
EOF

# A 10 kg point mass at the wrist of a massless forearm (density 1e-6): the closed form.
out=$("$bin" torque fitted.glb --animation curl_10kg --payload 10@wrist --density 1e-6 -o light.glb 2> light.err) ||
  { fail "torque (light) failed: $(cat light.err)"; }
echo "$out" > light.out
/usr/bin/time -f "%e" -o time.txt "$bin" torque fitted.glb --animation curl_10kg --payload 10@wrist -o curl.glb > curl.out 2> curl.err ||
  fail "torque failed: $(cat curl.err)"
echo "torque on the 3 s clip at 30 fps: $(cat time.txt) s wall"
python3 - << 'EOF' || fail "torque against the closed form / the written track"
import math, re, sys
sys.path.insert(0, '.'); import glb
def qmul(a, b):
    ax, ay, az, aw = a; bx, by, bz, bw = b
    return (aw*bx + ax*bw + ay*bz - az*by, aw*by - ax*bz + ay*bw + az*bx, aw*bz + ax*by - ay*bx + az*bw, aw*bw - ax*bx - ay*by - az*bz)
def qrot(q, v):
    x, y, z, w = qmul(qmul(q, (v[0], v[1], v[2], 0.0)), (-q[0], -q[1], -q[2], q[3]))
    return (x, y, z)
def cross(a, b): return (a[1]*b[2] - a[2]*b[1], a[2]*b[0] - a[0]*b[2], a[0]*b[1] - a[1]*b[0])
doc, binary = glb.read('fitted.glb')
nodes = {n['name']: n for n in doc['nodes']}
sh, el, wr = nodes['shoulder'], nodes['elbow'], nodes['wrist']
q = qmul(sh['rotation'], el['rotation'])       # the elbow's world rotation at rest
axis = qrot(q, (1.0, 0.0, 0.0))                # flexion: R_rest · Rx(φ)
L = math.sqrt(sum(c * c for c in wr['translation']))
m, g, w = 10.0, 9.81, 2 * math.pi / 3
def tau(t):  # m L² φ̈ + m g L e_t,y with φ(t) = 60° (1 − cos ωt), the elbow fixed (shoulder at rest)
    phi = math.pi / 3 * (1 - math.cos(w * t))
    acc = math.pi / 3 * w * w * math.cos(w * t)
    half = (math.sin(phi / 2), 0.0, 0.0, math.cos(phi / 2))
    er = qrot(qmul(q, half), tuple(c / L for c in wr['translation']))
    return m * L * L * acc + m * g * L * cross(axis, er)[1]
times = [k / 30 for k in range(91)]
closed = [tau(t) for t in times]
peak = max(closed)
got = float(re.search(r'peak ([-+0-9.e]+)', open('light.out').read()).group(1))
print('closed-form peak %.4f N*m, torque --density 1e-6: %.4f' % (peak, got))
assert abs(got - peak) <= 0.01 * abs(peak), (got, peak)
# The written track: a pointer channel on the extension's torque value, LINEAR, 91 keys over 0..3 s,
# each the closed form clamped to the channel's range [0, 40], within 1% of the peak.
out, outbin = glb.read('light.glb')
assert 'KHR_animation_pointer' in out['extensionsUsed'] and 'KHR_animation_pointer' not in out.get('extensionsRequired', [])
anim = out['animations'][0]
ch = [c for c in anim['channels'] if c['target']['path'] == 'pointer']
assert len(ch) == 1, anim['channels']
node = [i for i, n in enumerate(out['nodes']) if 'TSK_torque_skinning' in n.get('extensions', {})][0]
assert ch[0]['target']['extensions']['KHR_animation_pointer']['pointer'] == '/nodes/%d/extensions/TSK_torque_skinning/torque/value' % node
s = anim['samplers'][ch[0]['sampler']]
assert s['interpolation'] == 'LINEAR'
t = glb.floats(out, outbin, s['input'])
v = glb.floats(out, outbin, s['output'])
assert len(t) == 91 and len(v) == 91 and t[0] == 0 and abs(t[-1] - 3) < 1e-6, (len(t), t[:2], t[-1])
assert out['accessors'][s['input']]['min'] == [t[0]] and out['accessors'][s['input']]['max'] == [t[-1]]
assert all(abs(a - b) < 1e-5 for a, b in zip(t, times))
for a, b in zip(v, closed):
    assert abs(a - min(max(b, 0.0), 40.0)) <= 0.01 * peak, (a, b)
clamped = sum(1 for b in closed if b < 0 or b > 40)
warn = re.search(r'(\d+) of 91 frames', open('light.err').read())
assert warn and abs(int(warn.group(1)) - clamped) <= 2, (warn and warn.group(0), clamped)
# The rest of the asset is the input's: every original accessor and bufferView, byte for byte.
assert out['accessors'][:len(doc['accessors'])] == doc['accessors'] and out['bufferViews'][:len(doc['bufferViews'])] == doc['bufferViews']
assert outbin[:len(binary)] == binary
assert {k: x for k, x in out.items() if k not in ('accessors', 'bufferViews', 'buffers', 'animations', 'extensionsUsed')} == \
       {k: x for k, x in doc.items() if k not in ('accessors', 'bufferViews', 'buffers', 'animations', 'extensionsUsed')}
# With the arm's own mass (muscle density) the elbow carries more than the payload alone.
full = float(re.search(r'peak ([-+0-9.e]+)', open('curl.out').read()).group(1))
mass = float(re.search(r'chain mass ([-+0-9.e]+) kg', open('curl.out').read()).group(1))
print('torque with the forearm and hand at 1060 kg/m^3 (%.3f kg): peak %.4f N*m' % (mass, full))
assert 0.5 < mass < 3.0 and full > got
EOF

# Running it again on its own output replaces the track (one pointer channel), the rest unchanged.
"$bin" --quiet torque curl.glb --animation 0 --payload 10@3 -o again.glb > /dev/null 2> again.err || fail "torque on its own output: $(cat again.err)"
python3 - << 'EOF' || fail "a second torque run did not replace the track"
import sys; sys.path.insert(0, '.'); import glb
a, _ = glb.read('curl.glb'); b, _ = glb.read('again.glb')
assert len(b['animations'][0]['channels']) == len(a['animations'][0]['channels']) == 2
assert len(b['animations'][0]['samplers']) == len(a['animations'][0]['samplers']) == 2
assert b['extensionsUsed'].count('KHR_animation_pointer') == 1
EOF

# lint and the Khronos validator.
"$bin" lint curl.glb > lint.txt 2>&1 || fail "lint reports problems on the torque output: $(head -5 lint.txt)"
npm_dir="$(dirname "$scratch")/npm"
if [ ! -d "$npm_dir/node_modules/gltf-validator" ]; then
  mkdir -p "$npm_dir"
  (cd "$npm_dir" && npm install gltf-validator@2.0.0-dev.3.10 --no-audit --no-fund --silent) || fail "npm install gltf-validator failed"
fi
node "$here/run_gltf_validator.mjs" --modules "$npm_dir" curl.glb > validator.txt 2>&1
grep -qE 'curl.glb: glTF-Validator [^:]*: 0 errors' validator.txt || fail "glTF-Validator reports errors: $(grep -E 'ERROR' validator.txt | head -5)"

# pose --animation (issue 17's other half) on the output, when this build has it.
if "$bin" pose --help 2>&1 | grep -q -- '--animation'; then
  "$bin" --quiet pose curl.glb --animation curl_10kg --time 1.5 -o posed.glb || fail "pose --animation curl_10kg --time 1.5 on the output"
else
  echo "note: pose has no --animation in this build; skipped"
fi

# Bad inputs: exit status and a message naming what is wrong.
expect() {  # expect CODE PATTERN ARGS...
  local code=$1 pattern=$2
  shift 2
  "$bin" torque "$@" > bad.out 2> bad.err
  local rc=$?
  [ "$rc" = "$code" ] || fail "torque $* exited $rc, not $code: $(cat bad.err)"
  grep -qE "$pattern" bad.err || fail "torque $*: message lacks '$pattern': $(cat bad.err)"
  grep -qE 'json\.exception|std::|what\(\)|terminate' bad.err && fail "torque $*: library text in the message: $(cat bad.err)"
  [ -e bad.glb ] && fail "torque $*: wrote an output" && rm -f bad.glb
  return 0
}
expect 1 "curl_10kg" fitted.glb --animation nosuch --payload 10@wrist -o bad.glb
expect 2 "payload joint 'nosuch'.*'elbow', 'wrist'" fitted.glb --animation curl_10kg --payload 10@nosuch -o bad.glb
expect 2 "payload joint 'shoulder'.*not in the chain" fitted.glb --animation curl_10kg --payload 10@shoulder -o bad.glb
for mass in -1 0 nan inf 1e400 x; do
  expect 2 "positive finite mass" fitted.glb --animation curl_10kg --payload "$mass@wrist" -o bad.glb
done
expect 2 "MASS@JOINT" fitted.glb --animation curl_10kg --payload 10 -o bad.glb
for density in 0 -1060 nan inf; do
  expect 2 "density" fitted.glb --animation curl_10kg --payload 10@wrist --density "$density" -o bad.glb
done
cp fitted.glb input_copy.glb
expect 2 "input" fitted.glb --animation curl_10kg --payload 10@wrist -o fitted.glb
cmp -s fitted.glb input_copy.glb || fail "torque -o INPUT changed the input"
python3 - << 'EOF'
import sys; sys.path.insert(0, '.'); import glb
doc, binary = glb.read('fitted.glb')
doc['animations'][0]['channels'][0]['target']['node'] = 3   # the clip turns the wrist, not the elbow
doc['animations'][0]['name'] = 'wrist_only'
glb.write('no_elbow.glb', doc, binary)
EOF
expect 1 "clip 'wrist_only' has no rotation channel for the torque joint 'elbow'" no_elbow.glb --animation wrist_only --payload 10@wrist -o bad.glb

[ "$status" = 0 ] && echo "ok: torque command"
exit "$status"
