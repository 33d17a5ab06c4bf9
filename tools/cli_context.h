// The CLI's run context: the program's interrupter (its signal handler's), the terminal
// progress line and messages on stderr, as `mscale` has always shown them.
#pragma once
#include "mscale/core/run_context.h"

namespace mscale::cli {

/// The one interrupter of the program: main()'s SIGINT/SIGTERM handler requests on it. A
/// static of the program, not of the library.
Interrupter& programInterrupter();

/// The context of one subcommand's run: `threads` (0: all cores), the program's interrupter,
/// the progress line on stderr when stderr is a terminal and not `quiet`, and the library's
/// messages ("resuming: ...") on stderr unless `quiet`.
class CliContext : public RunContext {
 public:
  CliContext(unsigned threads, bool quiet);
};

}  // namespace mscale::cli
