// The subcommands of the odocal binary. Each parses its own flags and returns
// the process exit status (apps/exit_codes.h).
#ifndef ODOCAL_APPS_COMMANDS_H_
#define ODOCAL_APPS_COMMANDS_H_

namespace odocal::apps {

int RunSimulate(int argc, char** argv);
int RunInfo(int argc, char** argv);
int RunCalibrate(int argc, char** argv);
int RunBatch(int argc, char** argv);
int RunDesignTrack(int argc, char** argv);
int RunValidate(int argc, char** argv);
int RunBagInfo(int argc, char** argv);
int RunImport(int argc, char** argv);

}  // namespace odocal::apps

#endif  // ODOCAL_APPS_COMMANDS_H_
