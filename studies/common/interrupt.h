// SIGINT and SIGTERM as a clean stop: the handler only raises the process-wide request of
// solvers/common/interrupt.h; the work notices it at its next check and unwinds (Interrupted),
// so a sweep keeps its journal and every other command leaves neither DIR nor a temporary
// folder. A second signal of the same kind takes its default action (the handler resets itself),
// so a run stuck in one long solve can still be stopped at once.
#pragma once

namespace concord {

void InstallInterruptHandlers();

}  // namespace concord
