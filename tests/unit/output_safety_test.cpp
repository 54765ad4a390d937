// The one output writer (<torqueskin/output_safety.h>, io/output_file, io/gltf_pair_output) on the
// cases a CLI test cannot stage reliably: a signal while a temporary exists, a write error on a
// regular file (RLIMIT_FSIZE stands in for a full disk), a device output, and .gltf + .bin pairs.
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <torqueskin/output_safety.h>
#include <torqueskin/types.h>

#include "io/gltf_pair_output.h"

namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) {
  fs::path dir = fs::temp_directory_path() / ("tsk_output_safety_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

size_t entries(const fs::path& dir) {
  size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

std::string write_error(const std::string& path, const std::string& bytes) {
  try {
    tsk::write_output_file(path, bytes);
  } catch (const tsk::FileError& e) {
    return e.what();
  }
  return {};
}

TEST(OutputSafety, SignalRemovesRegisteredTemporaries) {
  const fs::path dir = fresh_dir("signal");
  for (const int sig : {SIGINT, SIGTERM}) {
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      tsk::install_temp_file_cleanup();
      const std::string temp = tsk::make_temp_file_path((dir / "out.png").string());
      std::ofstream(temp) << "partial";
      ::raise(sig);
      ::_exit(0);  // not reached: the handler re-raises with the default action
    }
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig) << "the process must still die of the signal";
    EXPECT_EQ(entries(dir), 0u) << "signal " << sig << " left a temporary behind";
  }
}

TEST(OutputSafety, WriteErrorLeavesTheOldFileAndNoTemporary) {
  const fs::path dir = fresh_dir("enospc");
  const fs::path out = dir / "report.json";
  std::ofstream(out) << "old";
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    std::signal(SIGXFSZ, SIG_IGN);  // write() then fails with EFBIG, as a full disk fails with ENOSPC
    const rlimit limit{4096, 4096};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    const std::string e = write_error(out.string(), std::string(1 << 20, 'x'));
    ::_exit(e.find(out.string() + ": cannot write") == 0 ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "the error must name the output";
  EXPECT_EQ(read_text(out), "old");
  EXPECT_EQ(entries(dir), 1u) << "a temporary was left behind";
}

TEST(OutputSafety, DevicesAreWrittenInPlaceAndTheirErrorsReported) {
  // Private device nodes: a broken writer replaces these copies, never the machine's /dev/full.
  const fs::path dir = fresh_dir("devices");
  const fs::path full = dir / "full", null = dir / "null";
  if (::mknod(full.c_str(), S_IFCHR | 0666, makedev(1, 7)) != 0 || ::mknod(null.c_str(), S_IFCHR | 0666, makedev(1, 3)) != 0)
    GTEST_SKIP() << "mknod needs root";
  const std::string e = write_error(full.string(), "bytes");
  EXPECT_NE(e.find(full.string() + ": cannot write"), std::string::npos) << e;
  EXPECT_TRUE(fs::is_character_file(full)) << "the device node was replaced";
  EXPECT_EQ(write_error(null.string(), "bytes"), "");
  EXPECT_TRUE(fs::is_character_file(null));
  EXPECT_EQ(entries(dir), 2u);
}

TEST(OutputSafety, InputsAreNeverReplaced) {
  const fs::path dir = fresh_dir("inputs");
  const fs::path input = dir / "in.glb";
  std::ofstream(input) << "input";
  tsk::remember_input_file(input.string());
  fs::create_hard_link(input, dir / "hard.glb");
  fs::create_symlink(input, dir / "soft.glb");
  fs::create_directories(dir / "sub");
  for (const fs::path& alias : {input, dir / "hard.glb", dir / "soft.glb", dir / "sub" / ".." / "in.glb"}) {
    const std::string e = write_error(alias.string(), "output");
    EXPECT_NE(e.find("input"), std::string::npos) << alias << ": " << e;
  }
  EXPECT_EQ(read_text(input), "input");
  // A .gltf whose sidecar .bin would be an input.
  const fs::path bin = dir / "pair.bin";
  std::ofstream(bin) << "rig buffer";
  tsk::remember_input_file(bin.string());
  EXPECT_THROW(tsk::check_output_against_inputs((dir / "pair.gltf").string()), tsk::FileError);
  EXPECT_THROW(tsk::write_gltf_pair((dir / "pair.gltf").string(), tsk::ojson{{"buffers", {{{"byteLength", 4}}}}}, {1, 2, 3, 4}),
               tsk::FileError);
  EXPECT_EQ(read_text(bin), "rig buffer");
  EXPECT_FALSE(fs::exists(dir / "pair.gltf"));
}

// The outputs of one command (eval's CSV and report files) are distinct files: a link, a hard link or
// a `..` path from one to another is refused naming both; new paths are compared after their folder's
// links are resolved.
TEST(OutputSafety, OutputsOfOneCommandAreDistinct) {
  const fs::path dir = fresh_dir("distinct");
  std::ofstream(dir / "a.png") << "a";
  fs::create_symlink(dir / "a.png", dir / "soft.png");
  fs::create_hard_link(dir / "a.png", dir / "hard.png");
  fs::create_directories(dir / "sub");
  fs::create_directory_symlink(dir / "sub", dir / "sublink");
  EXPECT_NO_THROW(tsk::check_distinct_outputs({(dir / "a.png").string(), (dir / "b.png").string(), (dir / "sub" / "b.png").string()}));
  const std::vector<std::pair<fs::path, fs::path>> same{{dir / "a.png", dir / "soft.png"},
                                                        {dir / "a.png", dir / "hard.png"},
                                                        {dir / "a.png", dir / "sub" / ".." / "a.png"},
                                                        {dir / "sub" / "new.png", dir / "sublink" / "new.png"}};
  for (const auto& [first, second] : same) {
    try {
      tsk::check_distinct_outputs({first.string(), second.string()});
      ADD_FAILURE() << first << " and " << second << " passed as distinct";
    } catch (const tsk::FileError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(second.string() + ": is the same file as " + first.string(), 0), 0u) << what;
      EXPECT_NE(what.find("choose distinct output paths"), std::string::npos) << what;
    }
  }
  EXPECT_EQ(read_text(dir / "a.png"), "a");
}

TEST(OutputSafety, GltfPairIsReplacedOldOrNew) {
  const fs::path dir = fresh_dir("pair");
  const std::string gltf = (dir / "m.gltf").string();
  const tsk::ojson doc{{"asset", {{"version", "2.0"}}}, {"buffers", {{{"byteLength", 4}}}}};
  tsk::write_gltf_pair(gltf, doc, {1, 2, 3, 4});
  EXPECT_NE(read_text(gltf).find("\"m.bin\""), std::string::npos) << "a fresh pair keeps the plain name";
  tsk::write_gltf_pair(gltf, doc, {5, 6, 7, 8});
  const tsk::ojson second = tsk::ojson::parse(read_text(gltf));
  const std::string bin2 = second["buffers"][0]["uri"];
  EXPECT_NE(bin2, "m.bin") << "the new buffer must not be written over the one the old .gltf names";
  EXPECT_EQ(read_text(dir / bin2), std::string("\x05\x06\x07\x08"));
  EXPECT_FALSE(fs::exists(dir / "m.bin")) << "the old buffer stays once the new pair is in place";
  tsk::write_gltf_pair(gltf, doc, {9, 9, 9, 9});
  EXPECT_FALSE(fs::exists(dir / bin2));
  EXPECT_EQ(entries(dir), 2u);
}

}  // namespace
