// Exit statuses of the odocal command (CONTRACT).
#ifndef ODOCAL_APPS_EXIT_CODES_H_
#define ODOCAL_APPS_EXIT_CODES_H_

namespace odocal::apps {

constexpr int kExitOk = 0;
constexpr int kExitUsage = 2;       // Bad command line.
constexpr int kExitInput = 3;       // Invalid or unreadable input.
constexpr int kExitEstimation = 4;  // Singular, not converged, unusable.

}  // namespace odocal::apps

#endif  // ODOCAL_APPS_EXIT_CODES_H_
