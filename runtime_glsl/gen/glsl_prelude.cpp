// tsk_glsl_prelude OUT_DIR SHADER_DIR PASS...: the build step between tsk_layout.h and the shaders.
//   1. Writes OUT_DIR/tsk_prelude.glsl from tsk_layout.h: the workgroup size, the BINDING macro and the
//      parameter block `pc` (PassParams: TSK_PARAMS_COMMON, then the named sec[] slots of the pass the
//      shader #defines as TSK_PASS_<PASS>).
//   2. For every pass, reads SHADER_DIR/<pass>.comp and writes OUT_DIR/<pass>.comp with its #include
//      lines replaced by the files (no GL_GOOGLE_include_directive left): the self-contained text the
//      GL path compiles at run time, the .gl.spv is built from and the install ships.
//   3. Fails (exit 1, a message per problem) when PASS... is not kPassNames in order, when a shader does
//      not define its own TSK_PASS_<PASS>, reads pc.<name> for a name its pass does not have, or leaves
//      one of its pass's sec[] slots unread (the host fills it for this shader: a shader left behind).
// Files are rewritten only when their text changes.
#include <cctype>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "tsk_layout.h"

namespace {

using namespace tsk::gpu;

int errors = 0;
void fail(const std::string& message) {
  std::fprintf(stderr, "tsk_glsl_prelude: %s\n", message.c_str());
  ++errors;
}

bool read(const std::string& path, std::string& text) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream s;
  s << in.rdbuf();
  text = s.str();
  return true;
}

void write_if_changed(const std::string& path, const std::string& text) {
  std::string old;
  if (read(path, old) && old == text) return;
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) fail("cannot write " + path);
}

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

std::string prelude() {
  std::ostringstream o;
  o << "// Generated from runtime_glsl/host/tsk_layout.h by runtime_glsl/gen/glsl_prelude.cpp: do not edit.\n"
       "// The preamble of every pass: #define TSK_PASS_<PASS> (FEATURES, SKIN, ...), then include this file.\n"
       "// pc is tsk::gpu::PassParams: the common fields, then the pass's sec[] slots under their names.\n"
       "#ifndef TSK_PRELUDE_GLSL\n#define TSK_PRELUDE_GLSL\n\n"
    << "#define TSK_WORKGROUP_SIZE " << kWorkgroupSize << "\n"
    << "layout(local_size_x = TSK_WORKGROUP_SIZE) in;\n\n"
       "#ifdef VULKAN\n#define BINDING(b) layout(std430, set = 0, binding = b)\n#else\n"
       "#define BINDING(b) layout(std430, binding = b)\n#endif\n\n"
       "// Only 32-bit scalars: std140 (GL) and push-constant std430 (Vulkan) place them identically.\n"
       "#ifdef VULKAN\nlayout(push_constant) uniform Params {\n#else\nlayout(std140, binding = 0) uniform Params {\n#endif\n";
  for (const ParamName& n : kCommonParamNames) o << "  " << n.glsl_type << " " << n.name << ";\n";
  for (uint32_t p = 0; p < kPassCount; ++p) {
    const PassParamNames& pass = kPassParamNames[p];
    o << (p ? "#elif" : "#if") << " defined(TSK_PASS_" << upper(pass.pass) << ")\n";
    for (uint32_t i = 0; i < pass.count; ++i)
      o << "  " << pass.names[i].glsl_type << " " << pass.names[i].name << ";  // sec[" << i << "]\n";
  }
  o << "#else\n#error \"define TSK_PASS_<PASS> before the prelude\"\n#endif\n} pc;\n\n#endif  // TSK_PRELUDE_GLSL\n";
  return o.str();
}

// `text` with every `#include "name"` line replaced by the file (looked up in `dirs`), each file once.
std::string splice(const std::string& text, const std::string& what, const std::vector<std::string>& dirs, std::set<std::string>& seen,
                   int depth) {
  std::istringstream in(text);
  std::string out, line;
  while (std::getline(in, line)) {
    size_t b = line.find_first_not_of(" \t");
    const std::string t = b == std::string::npos ? "" : line.substr(b);
    if (t.rfind("#extension GL_GOOGLE_include_directive", 0) == 0) continue;
    if (t.rfind("#include", 0) == 0) {
      const size_t q0 = t.find('"'), q1 = q0 == std::string::npos ? q0 : t.find('"', q0 + 1);
      if (q1 == std::string::npos) {
        fail(what + ": only #include \"name\" is spliced: " + line);
        continue;
      }
      const std::string name = t.substr(q0 + 1, q1 - q0 - 1);
      std::string body;
      bool found = false;
      for (const std::string& d : dirs)
        if (read(d + "/" + name, body)) {
          found = true;
          break;
        }
      if (!found || depth > 8) {
        fail(what + ": cannot splice " + name);
        continue;
      }
      if (seen.insert(name).second)
        out += "// >>> " + name + " (spliced by the build)\n" + splice(body, name, dirs, seen, depth + 1) + "// <<< " + name + "\n";
      continue;
    }
    out += line + "\n";
  }
  return out;
}

// The text without // and /* */ comments.
std::string code_only(const std::string& s) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s.compare(i, 2, "//") == 0) {
      while (i < s.size() && s[i] != '\n') ++i;
      out += '\n';
    } else if (s.compare(i, 2, "/*") == 0) {
      const size_t e = s.find("*/", i + 2);
      i = e == std::string::npos ? s.size() : e + 1;
      out += ' ';
    } else {
      out += s[i];
    }
  }
  return out;
}

void check(const std::string& pass_name, const std::string& spliced, const PassParamNames& pass) {
  const std::string code = code_only(spliced), what = pass_name + ".comp";
  // Its own TSK_PASS_ define and no other.
  std::set<std::string> defines;
  for (size_t at = code.find("#define TSK_PASS_"); at != std::string::npos; at = code.find("#define TSK_PASS_", at + 1)) {
    size_t e = at + 8;
    while (e < code.size() && (std::isalnum(static_cast<unsigned char>(code[e])) || code[e] == '_')) ++e;
    defines.insert(code.substr(at + 8, e - at - 8));
  }
  const std::string own = "TSK_PASS_" + upper(pass_name);
  if (defines != std::set<std::string>{own})
    fail(what + ": must #define " + own + " (and no other TSK_PASS_) before including tsk_prelude.glsl");
  // pc.<name>: every name read is the pass's; every slot of the pass is read.
  std::set<std::string> known, read_names;
  for (const ParamName& n : kCommonParamNames) known.insert(n.name);
  for (uint32_t i = 0; i < pass.count; ++i) known.insert(pass.names[i].name);
  for (size_t at = code.find("pc."); at != std::string::npos; at = code.find("pc.", at + 1)) {
    if (at && (std::isalnum(static_cast<unsigned char>(code[at - 1])) || code[at - 1] == '_' || code[at - 1] == '.')) continue;
    size_t e = at + 3;
    while (e < code.size() && (std::isalnum(static_cast<unsigned char>(code[e])) || code[e] == '_')) ++e;
    const std::string name = code.substr(at + 3, e - at - 3);
    if (read_names.insert(name).second && !known.count(name))
      fail(what + ": reads pc." + name + ", which is not a PassParams name of pass " + pass_name + " (tsk_layout.h)");
  }
  for (uint32_t i = 0; i < pass.count; ++i)
    if (!read_names.count(pass.names[i].name))
      fail(what + ": never reads pc." + std::string(pass.names[i].name) + ", the host's sec[" + std::to_string(i) + "] for pass " +
           pass_name);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: tsk_glsl_prelude OUT_DIR SHADER_DIR PASS...\n");
    return 2;
  }
  const std::string out_dir = argv[1], shader_dir = argv[2];
  std::vector<std::string> passes(argv + 3, argv + argc);
  bool in_order = passes.size() == kPassCount;
  for (uint32_t p = 0; in_order && p < kPassCount; ++p) in_order = passes[p] == kPassNames[p] && passes[p] == kPassParamNames[p].pass;
  if (!in_order) fail("the passes named must be tsk::gpu::kPassNames, in Pass order");
  const std::string pre = prelude();
  write_if_changed(out_dir + "/tsk_prelude.glsl", pre);
  for (uint32_t p = 0; p < passes.size() && p < kPassCount; ++p) {
    std::string source;
    if (!read(shader_dir + "/" + passes[p] + ".comp", source)) {
      fail("cannot read " + shader_dir + "/" + passes[p] + ".comp");
      continue;
    }
    std::set<std::string> seen;
    const std::string spliced = splice(source, passes[p] + ".comp", {shader_dir, out_dir}, seen, 0);
    if (!seen.count("tsk_prelude.glsl")) fail(passes[p] + ".comp: must #include \"tsk_prelude.glsl\"");
    check(passes[p], spliced, kPassParamNames[p]);
    write_if_changed(out_dir + "/" + passes[p] + ".comp", spliced);
  }
  return errors ? 1 : 0;
}
