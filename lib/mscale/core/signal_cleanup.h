// Temporary outputs removed when a signal ends the process: the subcommands that never check
// for an interrupt (curvature, salient, simplify, edit, export, scales) keep the default action
// of SIGINT and SIGTERM, so that a signal still ends them at once; this handler first removes
// the files and folders registered here (OUT.part, OUT.lock, a salient OUTDIR.part), then
// re-raises the signal, so that the exit status still says which signal ended the run.
#pragma once
#include <string>

namespace mscale {

/// What a registered path is. Locks are removed last: once OUT.lock is gone a second run may
/// start and make its own OUT.part, which the dying run must not remove.
enum class TempKind { File, Folder, Lock };
/// Registers `path` for removal by the handler; returns a handle for unregisterTempPath, or -1
/// when the table is full (then the path is only removed by its owner's destructor, as before).
int registerTempPath(const std::string& path, TempKind kind = TempKind::File);
/// The path was committed or removed by its owner: the handler must leave it alone.
void unregisterTempPath(int handle);
/// Installs the handler for SIGINT, SIGTERM and SIGHUP, except where the signal is ignored
/// (nohup, a background job of a script): it removes the registered paths (async-signal-safe:
/// unlink, rmdir, getdents64 only), restores the default action and raises the signal again.
void removeTempPathsOnSignals();

}  // namespace mscale
