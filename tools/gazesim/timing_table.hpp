#pragma once
// gazesim --timing-table: issue 16's table of worlds with unknown timing (timing_table.cpp).

#include "options.hpp"

namespace gazesim {

/// Prints the table (Markdown) for the scenario and duration of `options`; 0 when every bound
/// holds, 1 when one does not, 2 on a usage error.
int run_timing_table(const Options& options);

}  // namespace gazesim
