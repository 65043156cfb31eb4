#pragma once
// From the solution vector to what `solve` reports (docs/fluid.md,
// "Forces and surface map"): the surface traction of every wall cell, the
// forces and torque on the intruder, the two modified lifts, and the y = 0
// plane field; and the velocity between the plane field's points, which
// `granlift fluid` integrates pathlines in (measure/pathlines.hpp).
#include <vector>

#include "fluid/fluid.hpp"

namespace granlift::fluid {

class Discretisation;

// Fills res.surface, res.field and the force fields of res from the
// solution x of d (u' on the faces, head Pi at the cell centres).
void post_process(const Discretisation& d, const std::vector<double>& x, Result& res);

// The y = 0 plane velocity (u, w) in the intruder frame, bilinear between
// the points of Result::field: a regular grid over |x|, |z| <= W with the
// points inside the intruder left out; those count as at rest, the velocity
// of a no-slip wall (for a free-slip wall this slows the flow in the grid
// cells that the surface cuts). No velocity outside the grid or inside the
// intruder (r < radius).
class PlaneFieldVelocity {
 public:
  // Throws FluidError when `field` is not such a grid.
  PlaneFieldVelocity(const std::vector<FieldPoint>& field, double radius);
  double x_min() const { return x0_; }
  double x_max() const { return x0_ + (n_ - 1) * h_; }
  bool operator()(double x, double z, double& u, double& w) const;

 private:
  int n_ = 0;                     // points per direction
  double x0_ = 0, z0_ = 0, h_ = 0;  // first point and spacing, m
  double radius_ = 0;
  std::vector<double> u_, w_;     // n x n, x fastest
};

}  // namespace granlift::fluid
