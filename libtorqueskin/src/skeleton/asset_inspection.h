// What the loader sees in a glTF asset: public, <torqueskin/inspect.h>; the JSON form as nlohmann here.
#pragma once
#include <torqueskin/inspect.h>

#include <nlohmann/json.hpp>

namespace tsk {

nlohmann::ordered_json inspection_json(const AssetInspection& inspection);

}  // namespace tsk
