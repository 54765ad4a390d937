// Where the extension reader (extension/extension_reader.h) reports what is wrong with a
// TSK_torque_skinning object: a code of issues/codes.h (its default severity is the table's), the RFC
// 6901 pointer of the offending value, and a message that says what is wrong. Two sinks: lint's
// Collector gathers every finding; ThrowingSink (load) throws tsk::Error on the first error.
#pragma once
#include <string>

namespace tsk {

class IssueSink {
 public:
  virtual ~IssueSink() = default;
  virtual void add(const std::string& code, const std::string& pointer, const std::string& message) = 0;
};

// Throws tsk::Error("FILE: POINTER: MESSAGE (CODE: what to do)") on the first code whose default
// severity is error; warnings, infos and hints are dropped (`torqueskin lint` shows them).
class ThrowingSink : public IssueSink {
 public:
  explicit ThrowingSink(std::string file) : file_(std::move(file)) {}
  void add(const std::string& code, const std::string& pointer, const std::string& message) override;

 private:
  std::string file_;
};

}  // namespace tsk
