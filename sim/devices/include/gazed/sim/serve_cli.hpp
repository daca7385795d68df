#pragma once
// gazesim serve's command line (gazesim-serve and `gazesim serve` both call it): plays VAL and
// the head's motor controller on two ptys for a daemon to open, prints `val: PATH` and
// `motor: PATH` on stdout, status lines on stderr and the ground-truth JSON summary on stdout
// at the end (docs/testing.md lists the flags and the fields).

namespace gazed::sim {

/// Parses `argv` (argv[0] is the program name) and runs the server until --duration has
/// passed or SIGINT/SIGTERM arrives. Returns the process exit status.
int serve_main(int argc, char** argv);

}  // namespace gazed::sim
