#pragma once
// `gazesim track`: gazed following a target streamed by the simulated tracker (track.cpp).

namespace gazesim {

/// argv[0] is "gazesim track"; returns the exit code.
int track_main(int argc, char** argv);

}  // namespace gazesim
