// Ctrl-C during a run: the first SIGINT asks the frame loop to stop after
// the frame in progress, so that every output is valid up to that frame;
// a second one ends the process at once.
#pragma once

namespace oba::cli {

void install_interrupt_handler();
bool interrupt_requested();

}  // namespace oba::cli
