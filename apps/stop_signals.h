// SIGINT and SIGTERM for commands that run one long library call (import):
// a thread waits for them, removes every registered temporary (files.h:
// the *.tmp.* files, a dataset directory being written, a bag's
// decompressed copies) and exits 128 + signal, leaving the outputs as they
// were. batch handles the signals itself (it stops between datasets).
#ifndef ODOCAL_APPS_STOP_SIGNALS_H_
#define ODOCAL_APPS_STOP_SIGNALS_H_

namespace odocal::apps {

// Call before any other thread starts.
void RemoveTemporariesOnStopSignals();

}  // namespace odocal::apps

#endif  // ODOCAL_APPS_STOP_SIGNALS_H_
