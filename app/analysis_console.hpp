#pragma once
// The AE analysis's summary as `aedem run` and `aedem analyze` print it.
#include "io/ae_analysis.hpp"

namespace aedem {

void print_summary(const AnalysisSummary &s);

} // namespace aedem
