// Items 0 … n−1 grouped by a key per item, as compressed rows: group g holds
// items[offset[g] .. offset[g + 1]), in ascending item order (a stable counting sort).
#pragma once
#include <cstdint>
#include <vector>

namespace tsk {

inline void group_by_key(const std::vector<uint32_t>& key, size_t groups, std::vector<uint32_t>& offset, std::vector<uint32_t>& items) {
  offset.assign(groups + 1, 0u);
  for (uint32_t k : key) ++offset[k + 1];
  for (size_t g = 0; g < groups; ++g) offset[g + 1] += offset[g];
  items.resize(key.size());
  std::vector<uint32_t> cursor(offset.begin(), offset.end() - 1);
  for (uint32_t i = 0; i < key.size(); ++i) items[cursor[key[i]]++] = i;
}

}  // namespace tsk
