// The temporary files being written right now, in a table a signal handler can read: on SIGINT or
// SIGTERM the handler unlinks them (async-signal-safe calls only) and re-raises the signal.
#pragma once
#include <string>

namespace tsk {

// Registers `path`; returns its slot, or -1 when the table is full (the file is then not cleaned
// up on a signal, but written all the same).
int register_temp_file(const std::string& path);
// Forgets slot `slot` (after the file was renamed or removed); -1 is ignored.
void unregister_temp_file(int slot);
// Forgets the slot holding `path`, if one does.
void unregister_temp_file(const std::string& path);

}  // namespace tsk
