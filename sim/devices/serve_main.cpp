// gazesim-serve: the simulated robot on ptys (gazed::sim::serve_main, serve_cli.hpp).

#include "gazed/sim/serve_cli.hpp"

int main(int argc, char** argv) { return gazed::sim::serve_main(argc, argv); }
