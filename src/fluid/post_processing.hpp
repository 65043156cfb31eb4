#pragma once
// From the solution vector to what `solve` reports (docs/fluid.md,
// "Forces and surface map"): the surface traction of every wall cell, the
// forces and torque on the intruder, the two modified lifts, and the y = 0
// plane field.
#include <vector>

#include "fluid/discretisation.hpp"
#include "fluid/fluid.hpp"

namespace granlift::fluid {

// Fills res.surface, res.field and the force fields of res from the
// solution x of d (u' on the faces, head Pi at the cell centres).
void post_process(const Discretisation& d, const std::vector<double>& x, Result& res);

}  // namespace granlift::fluid
