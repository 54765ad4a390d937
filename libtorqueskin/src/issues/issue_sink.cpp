#include "issues/issue_sink.h"

#include <torqueskin/types.h>

#include "issues/codes.h"

namespace tsk {

void ThrowingSink::add(const std::string& code, const std::string& pointer, const std::string& message) {
  const lint::CodeInfo* info = lint::find_code(code);
  if (info && info->severity != lint::Severity::Error) return;
  std::string what = file_ + ": " + pointer + ": " + message + " (" + code;
  if (info) what += std::string(": ") + info->fix;
  throw Error(what + "; `torqueskin lint " + file_ + "` lists every problem)");
}

}  // namespace tsk
