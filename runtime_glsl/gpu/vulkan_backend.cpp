// Vulkan device plumbing for GpuEvaluator: instance, the CPU device (Mesa lavapipe) when there is one
// (else the first device), host-visible buffers, one command buffer recorded once by tsk_vulkan.h and
// resubmitted every frame, timestamps per pass.
#include <array>
#include <cstdlib>
#include <cstring>

#include "backend.h"
#include "tsk_embedded_shaders.h"
#include "tsk_vulkan.h"

static_assert(std::size(tsk::gpu::embedded::spirv) == tsk::gpu::kPassCount && std::size(tsk::gpu::embedded::glsl) == tsk::gpu::kPassCount,
              "the embedded shaders are the passes, in Pass order");

namespace tsk {

namespace {

void check(VkResult r, const char* what) {
  if (r != VK_SUCCESS) throw Error(std::string("Vulkan: ") + what + " failed (VkResult " + std::to_string(static_cast<int>(r)) + ")");
}

struct Buffer {
  VkBuffer buffer = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  void* mapped = nullptr;
  VkDeviceSize size = 0;
};

class VulkanBackend final : public GpuEvaluator::Backend {
 public:
  ~VulkanBackend() override { cleanup(); }

  void init(const GpuBlob& blob, size_t output_bytes, uint32_t narrow_level) {
    VkApplicationInfo app{};
    app.sType = VK_STRUCTURE_TYPE_APPLICATION_INFO;
    app.pApplicationName = "torqueskin";
    app.apiVersion = VK_API_VERSION_1_1;
    VkInstanceCreateInfo ici{};
    ici.sType = VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO;
    ici.pApplicationInfo = &app;
    check(vkCreateInstance(&ici, nullptr, &instance_),
          "vkCreateInstance (is a Vulkan driver installed? mesa-vulkan-drivers gives lavapipe)");
    uint32_t count = 0;
    vkEnumeratePhysicalDevices(instance_, &count, nullptr);
    if (!count) throw Error("Vulkan: no physical device; install mesa-vulkan-drivers (lavapipe) for a CPU device");
    std::vector<VkPhysicalDevice> devices(count);
    vkEnumeratePhysicalDevices(instance_, &count, devices.data());
    // The CPU device (lavapipe) by default: the reference path needs no GPU and no environment.
    // TSK_VULKAN_DEVICE=gpu prefers a discrete, then an integrated GPU (runtime_glsl/bench/run_gpu_bench.sh).
    const char* want = std::getenv("TSK_VULKAN_DEVICE");
    const bool gpu = want && std::strcmp(want, "gpu") == 0;
    auto rank = [&](VkPhysicalDeviceType t) {
      if (gpu)
        return t == VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU     ? 3
               : t == VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU ? 2
               : t == VK_PHYSICAL_DEVICE_TYPE_CPU            ? 0
                                                             : 1;
      return t == VK_PHYSICAL_DEVICE_TYPE_CPU ? 3 : 1;
    };
    physical_ = devices[0];
    int best = -1;
    for (VkPhysicalDevice d : devices) {
      VkPhysicalDeviceProperties p;
      vkGetPhysicalDeviceProperties(d, &p);
      if (rank(p.deviceType) > best) {
        best = rank(p.deviceType);
        physical_ = d;
      }
    }
    vkGetPhysicalDeviceProperties(physical_, &properties_);
    uint32_t families = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(physical_, &families, nullptr);
    std::vector<VkQueueFamilyProperties> fam(families);
    vkGetPhysicalDeviceQueueFamilyProperties(physical_, &families, fam.data());
    family_ = families;
    for (uint32_t i = 0; i < families; ++i)
      if (fam[i].queueFlags & VK_QUEUE_COMPUTE_BIT) {
        family_ = i;
        break;
      }
    if (family_ == families) throw Error(std::string("Vulkan: device ") + properties_.deviceName + " has no compute queue");
    const bool timestamps = fam[family_].timestampValidBits > 0 && properties_.limits.timestampPeriod > 0;
    const float priority = 1.0f;
    VkDeviceQueueCreateInfo qci{};
    qci.sType = VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO;
    qci.queueFamilyIndex = family_;
    qci.queueCount = 1;
    qci.pQueuePriorities = &priority;
    VkDeviceCreateInfo dci{};
    dci.sType = VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO;
    dci.queueCreateInfoCount = 1;
    dci.pQueueCreateInfos = &qci;
    check(vkCreateDevice(physical_, &dci, nullptr, &device_), "vkCreateDevice");
    vkGetDeviceQueue(device_, family_, 0, &queue_);

    const std::array<size_t, 4> sizes = buffer_bytes(blob, output_bytes);
    blob_ = make_buffer(sizes[0]);
    std::memcpy(blob_.mapped, blob.words.data(), blob.bytes());
    frame_ = make_buffer(sizes[1]);
    work_ = make_buffer(sizes[2]);
    output_ = make_buffer(sizes[3]);

    gpu::vk::Shaders shaders;
    for (uint32_t p = 0; p < gpu::kPassCount; ++p) {
      shaders.code[p] = gpu::embedded::spirv[p];
      shaders.bytes[p] = gpu::embedded::spirv_bytes[p];
    }
    check(runtime_.create(device_, shaders, blob.words.data(), {blob_.buffer, 0, blob_.size}, {frame_.buffer, 0, frame_.size},
                          {work_.buffer, 0, work_.size}, {output_.buffer, 0, output_.size}, {}, VK_NULL_HANDLE, narrow_level),
          "creating the torqueskin pipelines");

    if (timestamps) {
      VkQueryPoolCreateInfo qp{};
      qp.sType = VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO;
      qp.queryType = VK_QUERY_TYPE_TIMESTAMP;
      qp.queryCount = gpu::vk::Runtime::kTimestampCount;
      check(vkCreateQueryPool(device_, &qp, nullptr, &queries_), "vkCreateQueryPool");
    }
    VkCommandPoolCreateInfo cpi{};
    cpi.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO;
    cpi.queueFamilyIndex = family_;
    check(vkCreateCommandPool(device_, &cpi, nullptr, &command_pool_), "vkCreateCommandPool");
    VkCommandBufferAllocateInfo cai{};
    cai.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
    cai.commandPool = command_pool_;
    cai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    cai.commandBufferCount = 1;
    check(vkAllocateCommandBuffers(device_, &cai, &cmd_), "vkAllocateCommandBuffers");
    VkCommandBufferBeginInfo begin{};
    begin.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
    check(vkBeginCommandBuffer(cmd_, &begin), "vkBeginCommandBuffer");
    // Recorded once: the push constants never change, only the frame buffer's contents do.
    runtime_.record(cmd_, queries_, 0, {VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT});
    check(vkEndCommandBuffer(cmd_), "vkEndCommandBuffer");
    VkFenceCreateInfo fci{};
    fci.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
    check(vkCreateFence(device_, &fci, nullptr, &fence_), "vkCreateFence");
  }

  void cleanup() {
    if (!device_) {
      if (instance_) vkDestroyInstance(instance_, nullptr);
      instance_ = VK_NULL_HANDLE;
      return;
    }
    vkDeviceWaitIdle(device_);
    runtime_.destroy();
    if (fence_) vkDestroyFence(device_, fence_, nullptr);
    if (command_pool_) vkDestroyCommandPool(device_, command_pool_, nullptr);
    if (queries_) vkDestroyQueryPool(device_, queries_, nullptr);
    for (Buffer* b : {&blob_, &frame_, &work_, &output_}) {
      if (b->buffer) vkDestroyBuffer(device_, b->buffer, nullptr);
      if (b->memory) vkFreeMemory(device_, b->memory, nullptr);
    }
    vkDestroyDevice(device_, nullptr);
    vkDestroyInstance(instance_, nullptr);
    device_ = VK_NULL_HANDLE;
    instance_ = VK_NULL_HANDLE;
  }

  void run(const float* frame, size_t frame_bytes, float* output, size_t output_bytes) override {
    std::memcpy(frame_.mapped, frame, frame_bytes);
    VkSubmitInfo si{};
    si.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
    si.commandBufferCount = 1;
    si.pCommandBuffers = &cmd_;
    check(vkQueueSubmit(queue_, 1, &si, fence_), "vkQueueSubmit");
    check(vkWaitForFences(device_, 1, &fence_, VK_TRUE, UINT64_MAX), "vkWaitForFences");
    check(vkResetFences(device_, 1, &fence_), "vkResetFences");
    std::memcpy(output, output_.mapped, output_bytes);
    if (queries_) {
      uint64_t ts[gpu::vk::Runtime::kTimestampCount];
      if (vkGetQueryPoolResults(device_, queries_, 0, gpu::vk::Runtime::kTimestampCount, sizeof ts, ts, sizeof(uint64_t),
                                VK_QUERY_RESULT_64_BIT) == VK_SUCCESS) {
        pass_ms_.resize(gpu::kPassCount);
        for (uint32_t p = 0; p < gpu::kPassCount; ++p)
          pass_ms_[p] = 1e-6 * properties_.limits.timestampPeriod * static_cast<double>(ts[p + 1] - ts[p]);
      }
    }
  }

  std::string name() const override { return std::string("Vulkan ") + properties_.deviceName; }
  size_t dispatches() const override { return runtime_.dispatch_count(); }
  std::vector<double> pass_ms() const override { return pass_ms_; }

 private:
  Buffer make_buffer(size_t bytes) {
    Buffer b;
    b.size = bytes;
    VkBufferCreateInfo bci{};
    bci.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO;
    bci.size = b.size;
    bci.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT;
    check(vkCreateBuffer(device_, &bci, nullptr, &b.buffer), "vkCreateBuffer");
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(device_, b.buffer, &req);
    VkPhysicalDeviceMemoryProperties mem;
    vkGetPhysicalDeviceMemoryProperties(physical_, &mem);
    const VkMemoryPropertyFlags want = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
    uint32_t type = mem.memoryTypeCount;
    for (uint32_t i = 0; i < mem.memoryTypeCount; ++i)
      if ((req.memoryTypeBits & (1u << i)) && (mem.memoryTypes[i].propertyFlags & want) == want) {
        type = i;
        break;
      }
    if (type == mem.memoryTypeCount) throw Error("Vulkan: no host-visible coherent memory type for the torqueskin buffers");
    VkMemoryAllocateInfo mai{};
    mai.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO;
    mai.allocationSize = req.size;
    mai.memoryTypeIndex = type;
    check(vkAllocateMemory(device_, &mai, nullptr, &b.memory), "vkAllocateMemory");
    check(vkBindBufferMemory(device_, b.buffer, b.memory, 0), "vkBindBufferMemory");
    check(vkMapMemory(device_, b.memory, 0, VK_WHOLE_SIZE, 0, &b.mapped), "vkMapMemory");
    return b;
  }

  VkInstance instance_ = VK_NULL_HANDLE;
  VkPhysicalDevice physical_ = VK_NULL_HANDLE;
  VkPhysicalDeviceProperties properties_{};
  uint32_t family_ = 0;
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  Buffer blob_, frame_, work_, output_;
  gpu::vk::Runtime runtime_;
  VkQueryPool queries_ = VK_NULL_HANDLE;
  VkCommandPool command_pool_ = VK_NULL_HANDLE;
  VkCommandBuffer cmd_ = VK_NULL_HANDLE;
  VkFence fence_ = VK_NULL_HANDLE;
  std::vector<double> pass_ms_;
};

}  // namespace

std::unique_ptr<GpuEvaluator::Backend> make_vulkan_backend(const GpuBlob& blob, size_t output_bytes, uint32_t narrow_level) {
  return make_backend<VulkanBackend>(blob, output_bytes, narrow_level);
}

}  // namespace tsk
