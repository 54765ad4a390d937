// tsk_vulkan.h — header-only Vulkan host helper for the torqueskin GLSL runtime.
//
// Takes engine-owned buffers (blob, frame, work, output: VK_BUFFER_USAGE_STORAGE_BUFFER_BIT) and
// the SPIR-V of the 7 passes; creates the pipelines, one descriptor set and one pipeline layout at
// create(), then record() writes every dispatch of a frame into the engine's command buffer, with
// push constants that never change (so the command buffer can be recorded once and resubmitted).
// Nothing is allocated after create(). Per frame the engine only writes the frame buffer
// (torque, skinning matrices, joint rotations: see tsk_layout.h / README.md) before submitting.
//
//   tsk::gpu::vk::Runtime rt;
//   rt.create(device, shaders, blob_words, {blob_buf, 0, blob_bytes}, {frame_buf, 0, frame_bytes},
//             {work_buf, 0, work_bytes}, {vertex_buf, 0, VK_WHOLE_SIZE});
//   rt.record(cmd);   // + a barrier into the vertex-input stage (or what `final` says)
//   ...
//   rt.destroy();
#pragma once
#include <vulkan/vulkan.h>

#include <vector>

#include "tsk_layout.h"

namespace tsk::gpu::vk {

struct BufferRange {
  VkBuffer buffer = VK_NULL_HANDLE;
  VkDeviceSize offset = 0;
  VkDeviceSize range = VK_WHOLE_SIZE;
};

// SPIR-V per pass (indexed by tsk::gpu::Pass), e.g. the .spv files the build writes.
struct Shaders {
  const uint32_t* code[kPassCount] = {};
  size_t bytes[kPassCount] = {};
};

// Where the results must be visible after record(): defaults to vertex input.
struct FinalBarrier {
  VkPipelineStageFlags stage = VK_PIPELINE_STAGE_VERTEX_INPUT_BIT;
  VkAccessFlags access = VK_ACCESS_VERTEX_ATTRIBUTE_READ_BIT;
};

class Runtime {
 public:
  // Timestamps written by record() when given a query pool: one before the first pass and one after
  // each pass (kPassCount + 1), so stage s took ts[s + 1] − ts[s].
  static constexpr uint32_t kTimestampCount = kPassCount + 1;

  // blob_words: a host copy of the blob (header and level pointers size the dispatches).
  VkResult create(VkDevice device, const Shaders& shaders, const uint32_t* blob_words, BufferRange blob, BufferRange frame,
                  BufferRange work, BufferRange output, const OutputLayout& layout = {}, VkPipelineCache cache = VK_NULL_HANDLE,
                  uint32_t narrow_level = kNarrowLevel) {
    device_ = device;
    VkDescriptorSetLayoutBinding bindings[4] = {};
    for (uint32_t b = 0; b < 4; ++b) {
      bindings[b].binding = b;
      bindings[b].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
      bindings[b].descriptorCount = 1;
      bindings[b].stageFlags = VK_SHADER_STAGE_COMPUTE_BIT;
    }
    VkDescriptorSetLayoutCreateInfo dsl{};
    dsl.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO;
    dsl.bindingCount = 4;
    dsl.pBindings = bindings;
    VkResult r = vkCreateDescriptorSetLayout(device, &dsl, nullptr, &set_layout_);
    if (r != VK_SUCCESS) return r;
    VkPushConstantRange push{VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(PassParams)};
    VkPipelineLayoutCreateInfo pl{};
    pl.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO;
    pl.setLayoutCount = 1;
    pl.pSetLayouts = &set_layout_;
    pl.pushConstantRangeCount = 1;
    pl.pPushConstantRanges = &push;
    if ((r = vkCreatePipelineLayout(device, &pl, nullptr, &pipeline_layout_)) != VK_SUCCESS) return r;
    VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 4};
    VkDescriptorPoolCreateInfo dp{};
    dp.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
    dp.maxSets = 1;
    dp.poolSizeCount = 1;
    dp.pPoolSizes = &size;
    if ((r = vkCreateDescriptorPool(device, &dp, nullptr, &pool_)) != VK_SUCCESS) return r;
    VkDescriptorSetAllocateInfo da{};
    da.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO;
    da.descriptorPool = pool_;
    da.descriptorSetCount = 1;
    da.pSetLayouts = &set_layout_;
    if ((r = vkAllocateDescriptorSets(device, &da, &set_)) != VK_SUCCESS) return r;
    const BufferRange ranges[4] = {blob, frame, work, output};
    VkDescriptorBufferInfo infos[4];
    VkWriteDescriptorSet writes[4];
    for (uint32_t b = 0; b < 4; ++b) {
      infos[b] = {ranges[b].buffer, ranges[b].offset, ranges[b].range};
      writes[b] = {};
      writes[b].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
      writes[b].dstSet = set_;
      writes[b].dstBinding = b;
      writes[b].descriptorCount = 1;
      writes[b].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
      writes[b].pBufferInfo = &infos[b];
    }
    vkUpdateDescriptorSets(device, 4, writes, 0, nullptr);
    for (uint32_t p = 0; p < kPassCount; ++p) {
      VkShaderModuleCreateInfo sm{};
      sm.sType = VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO;
      sm.codeSize = shaders.bytes[p];
      sm.pCode = shaders.code[p];
      VkShaderModule module;
      if ((r = vkCreateShaderModule(device, &sm, nullptr, &module)) != VK_SUCCESS) return r;
      VkComputePipelineCreateInfo cp{};
      cp.sType = VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO;
      cp.stage = {};
      cp.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
      cp.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
      cp.stage.module = module;
      cp.stage.pName = "main";
      cp.layout = pipeline_layout_;
      r = vkCreateComputePipelines(device, cache, 1, &cp, nullptr, &pipelines_[p]);
      vkDestroyShaderModule(device, module, nullptr);
      if (r != VK_SUCCESS) return r;
    }
    frame_dispatches(blob_words, layout, dispatches_, narrow_level);
    return VK_SUCCESS;
  }

  void record(VkCommandBuffer cmd, VkQueryPool timestamps = VK_NULL_HANDLE, uint32_t first_query = 0, FinalBarrier final = {}) const {
    if (timestamps) {
      vkCmdResetQueryPool(cmd, timestamps, first_query, kTimestampCount);
      vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, timestamps, first_query);
    }
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_layout_, 0, 1, &set_, 0, nullptr);
    VkMemoryBarrier between{};
    between.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
    between.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
    between.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT;
    uint32_t bound = kPassCount, stage = 0;  // stage: timestamps written so far − 1
    for (size_t i = 0; i < dispatches_.size(); ++i) {
      const DispatchDesc& d = dispatches_[i];
      if (timestamps)
        for (; stage < d.pass; ++stage) vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, timestamps, first_query + stage + 1);
      if (d.pass != bound) vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipelines_[bound = d.pass]);
      vkCmdPushConstants(cmd, pipeline_layout_, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(PassParams), &d.params);
      vkCmdDispatch(cmd, d.groups, 1, 1);
      // Skinning does not read what the feature pass writes; every later pass reads its predecessors.
      if (d.pass == kPassFeatures) continue;
      const bool last = i + 1 == dispatches_.size();
      VkMemoryBarrier b = between;
      if (last) b.dstAccessMask = final.access;
      vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                           last ? final.stage : VkPipelineStageFlags{VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT}, 0, 1, &b, 0, nullptr, 0,
                           nullptr);
    }
    if (timestamps)
      for (; stage < kPassCount; ++stage)
        vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, timestamps, first_query + stage + 1);
  }

  size_t dispatch_count() const { return dispatches_.size(); }

  void destroy() {
    if (!device_) return;
    for (VkPipeline& p : pipelines_) {
      if (p) vkDestroyPipeline(device_, p, nullptr);
      p = VK_NULL_HANDLE;
    }
    if (pool_) vkDestroyDescriptorPool(device_, pool_, nullptr);
    if (pipeline_layout_) vkDestroyPipelineLayout(device_, pipeline_layout_, nullptr);
    if (set_layout_) vkDestroyDescriptorSetLayout(device_, set_layout_, nullptr);
    pool_ = VK_NULL_HANDLE;
    pipeline_layout_ = VK_NULL_HANDLE;
    set_layout_ = VK_NULL_HANDLE;
    device_ = VK_NULL_HANDLE;
  }

 private:
  VkDevice device_ = VK_NULL_HANDLE;
  VkDescriptorSetLayout set_layout_ = VK_NULL_HANDLE;
  VkPipelineLayout pipeline_layout_ = VK_NULL_HANDLE;
  VkDescriptorPool pool_ = VK_NULL_HANDLE;
  VkDescriptorSet set_ = VK_NULL_HANDLE;
  VkPipeline pipelines_[kPassCount] = {};
  std::vector<DispatchDesc> dispatches_;
};

}  // namespace tsk::gpu::vk
