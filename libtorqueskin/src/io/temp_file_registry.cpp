#include "io/temp_file_registry.h"

#include <torqueskin/output_safety.h>

#include <atomic>
#include <csignal>
#include <cstring>

#include <unistd.h>

namespace tsk {

namespace {

constexpr int kTempSlots = 64;         // more outputs than any command writes at once
constexpr size_t kTempPathMax = 4096;  // PATH_MAX on Linux

enum SlotState : int { kFree = 0, kFilling = 1, kLive = 2 };

// Plain arrays and lock-free atomics: the handler may run at any point of register/unregister.
struct TempSlot {
  std::atomic<int> state{kFree};
  char path[kTempPathMax];
};
TempSlot g_slots[kTempSlots];

extern "C" void remove_temps_and_die(int signal_number) {
  for (TempSlot& slot : g_slots)
    if (slot.state.load() == kLive) ::unlink(slot.path);
  std::signal(signal_number, SIG_DFL);
  std::raise(signal_number);
}

}  // namespace

int register_temp_file(const std::string& path) {
  if (path.size() >= kTempPathMax) return -1;
  for (int i = 0; i < kTempSlots; ++i) {
    int expected = kFree;
    if (!g_slots[i].state.compare_exchange_strong(expected, kFilling)) continue;
    std::memcpy(g_slots[i].path, path.c_str(), path.size() + 1);
    g_slots[i].state.store(kLive);
    return i;
  }
  return -1;
}

void unregister_temp_file(int slot) {
  if (slot >= 0 && slot < kTempSlots) g_slots[slot].state.store(kFree);
}

void unregister_temp_file(const std::string& path) {
  for (int i = 0; i < kTempSlots; ++i)
    if (g_slots[i].state.load() == kLive && path == g_slots[i].path) unregister_temp_file(i);
}

void install_temp_file_cleanup() {
  static_assert(std::atomic<int>::is_always_lock_free, "the signal handler reads the slots' state");
  for (const int signal_number : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction current {};
    if (::sigaction(signal_number, nullptr, &current) == 0 && current.sa_handler == SIG_IGN) continue;  // nohup, background jobs
    struct sigaction action {};
    action.sa_handler = remove_temps_and_die;
    sigemptyset(&action.sa_mask);
    ::sigaction(signal_number, &action, nullptr);
  }
}

}  // namespace tsk
