#include "apps/stop_signals.h"

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <thread>

#include "odocal/files.h"

namespace odocal::apps {

void RemoveTemporariesOnStopSignals() {
  sigset_t stop;
  sigemptyset(&stop);
  sigaddset(&stop, SIGINT);
  sigaddset(&stop, SIGTERM);
  // An ignored signal would be discarded before sigwait sees it (a shell
  // starts background jobs with SIGINT ignored); batch overrides it alike.
  ::signal(SIGINT, SIG_DFL);
  ::signal(SIGTERM, SIG_DFL);
  // Blocked here, inherited by every later thread: only the waiter gets them.
  pthread_sigmask(SIG_BLOCK, &stop, nullptr);
  std::thread([stop]() {
    int signal_number = 0;
    if (sigwait(&stop, &signal_number) != 0) return;
    RemoveTemporaries();
    static constexpr char kMessage[] =
        "odocal: stopped by a signal; temporary files removed, outputs left "
        "as they were\n";
    [[maybe_unused]] const ssize_t written =
        ::write(STDERR_FILENO, kMessage, sizeof(kMessage) - 1);
    ::_exit(128 + signal_number);
  }).detach();
}

}  // namespace odocal::apps
