// The hardened loader entry (io/gltf_guard.h) on the paths the CLI tests do not reach: loading from
// memory through a caller's reader (fit's load_example_set_from_memory), data: URIs, the GLB header,
// and the process-wide opt-out of <torqueskin/load_policy.h>.
#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <functional>
#include <string>

#include <torqueskin/load_policy.h>
#include <torqueskin/types.h>

#include "io/accessor.h"
#include "io/gltf_load.h"

namespace {

const std::string kAsset = R"({"asset":{"version":"2.0"})";
const std::string kData12 = R"("data:application/octet-stream;base64,AAAAAAAAAAAAAAAA")";

std::string load_error(const std::string& bytes, const std::function<std::string(const std::string&)>* reader = nullptr) {
  tinygltf::Model model;
  try {
    tsk::load_gltf_from_memory(bytes, "mem.gltf", "dir", model, nullptr, reader);
  } catch (const tsk::Error& e) {
    return e.what();
  }
  return {};
}

std::string with_accessor(const std::string& count, const std::string& buffer_length = "12") {
  return kAsset + R"(,"buffers":[{"uri":)" + kData12 + R"(,"byteLength":)" + buffer_length +
         R"(}],"bufferViews":[{"buffer":0,"byteLength":12}],)" + R"("accessors":[{"bufferView":0,"componentType":5126,"count":)" + count +
         R"(,"type":"VEC3"}]})";
}

TEST(LoadGuard, ValidFromMemoryLoads) { EXPECT_EQ(load_error(with_accessor("1")), ""); }

TEST(LoadGuard, DeepNestingIsRefusedBeforeParsing) {
  const std::string deep = kAsset + R"(,"extras":)" + std::string(20000, '[') + std::string(20000, ']') + "}";
  const std::string e = load_error(deep);
  EXPECT_NE(e.find("mem.gltf: the JSON nests 20001 levels deep"), std::string::npos) << e;
}

TEST(LoadGuard, CountsAreCheckedAgainstTheView) {
  for (const char* count : {"2", "100000000", "2147483647", "4294967295", "1e8"}) {
    const std::string e = load_error(with_accessor(count));
    EXPECT_NE(e.find("mem.gltf: /accessors/0/count:"), std::string::npos) << count << ": " << e;
  }
}

TEST(LoadGuard, DataUriShorterThanByteLength) {
  const std::string e = load_error(with_accessor("1", "100"));
  EXPECT_NE(e.find("mem.gltf: /buffers/0/byteLength: is 100 but its data: URI has only 12 bytes"), std::string::npos) << e;
}

TEST(LoadGuard, GlbHeaderLongerThanTheBytes) {
  std::string glb("glTF\x02\0\0\0\xff\xff\0\0\0\0\0\0JSON", 20);
  const std::string e = load_error(glb);
  EXPECT_NE(e.find("mem.gltf: the GLB header says the file has 65535 bytes but it has 20"), std::string::npos) << e;
}

TEST(LoadGuard, ReaderUrisStayInsideTheFolderUnlessAllowed) {
  int reads = 0;
  const std::function<std::string(const std::string&)> reader = [&](const std::string&) {
    ++reads;
    return std::string(12, '\0');
  };
  for (const char* uri : {"../x.bin", "%2e%2e/x.bin", "a/../../x.bin", "/x.bin", "file:///x.bin", "https://example.com/x.bin"}) {
    const std::string asset = kAsset + R"(,"buffers":[{"uri":")" + uri + R"(","byteLength":12}]})";
    const std::string e = load_error(asset, &reader);
    EXPECT_NE(e.find("mem.gltf: /buffers/0/uri: the URI '" + std::string(uri) + "'"), std::string::npos) << e;
  }
  EXPECT_EQ(reads, 0);
  const std::string inside = kAsset + R"(,"buffers":[{"uri":"sub/../x.bin","byteLength":12}]})";
  EXPECT_EQ(load_error(inside, &reader), "");
  tsk::set_allow_external_uris(true);
  const std::string outside = kAsset + R"(,"buffers":[{"uri":"../x.bin","byteLength":12}]})";
  const std::string allowed = load_error(outside, &reader);
  tsk::set_allow_external_uris(false);
  EXPECT_EQ(allowed, "");
  EXPECT_GT(reads, 0);
}

}  // namespace

namespace {

// The accessor reader's own bounds (io/accessor.cpp), behind the guard: each message states the
// comparison that failed, never "needs N bytes, the view has N".
std::string accessor_error(size_t buffer_bytes, size_t view_offset, size_t view_length, size_t count) {
  tinygltf::Model model;
  model.buffers.resize(1);
  model.buffers[0].data.resize(buffer_bytes);
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = view_offset;
  view.byteLength = view_length;
  model.bufferViews.push_back(view);
  tinygltf::Accessor accessor;
  accessor.bufferView = 0;
  accessor.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  accessor.type = TINYGLTF_TYPE_VEC3;
  accessor.count = count;
  model.accessors.push_back(accessor);
  try {
    tsk::read_accessor_as_double(model, 0, "mem.gltf: /accessors/0");
  } catch (const tsk::Error& e) {
    return e.what();
  }
  return {};
}

}  // namespace

TEST(AccessorBounds, MessagesStateTheFailedComparison) {
  EXPECT_EQ(accessor_error(24, 0, 24, 2), "");
  const std::string past_view = accessor_error(24, 0, 24, 3);
  EXPECT_NE(past_view.find("needs 36 bytes, the view has only 24"), std::string::npos) << past_view;
  const std::string past_buffer = accessor_error(24, 12, 24, 2);  // the view itself overruns the buffer
  EXPECT_NE(past_buffer.find("runs past the end of buffer 0 (24 bytes)"), std::string::npos) << past_buffer;
  EXPECT_EQ(past_buffer.find("needs 24 bytes, the view has 24"), std::string::npos) << past_buffer;
  const std::string huge = accessor_error(24, 0, 24, size_t(1) << 62);  // no overflow of the byte count
  EXPECT_NE(huge.find("the view has only 24"), std::string::npos) << huge;
}
