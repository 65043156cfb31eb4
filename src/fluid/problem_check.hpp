#pragma once
#include "fluid/fluid.hpp"

namespace granlift::fluid {

// Throws FluidError naming the first field of p that is out of range.
void check_problem(const Problem& p);

}  // namespace granlift::fluid
