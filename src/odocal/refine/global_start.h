// The global start strategy (docs/refinement.md): screen a coarse grid over
// the (E_b, E_d) box with the problem's own cost, solve from the best
// distinct grid minima, keep the distinct minima found.
//
// Units & frames: E_b, E_d, E_s are dimensionless; the grid step is chosen
// in heading phase (radians of predicted heading per grid step).
#ifndef ODOCAL_REFINE_GLOBAL_START_H_
#define ODOCAL_REFINE_GLOBAL_START_H_

#include <vector>

#include "odocal/refine/problem.h"
#include "odocal/refine/terms.h"

namespace odocal::internal {

// A local minimum (8-neighbour) of the screening grid.
struct GridMinimum {
  double e_b = 1.0;
  double e_d = 1.0;
  double cost = 0.0;
};

struct GridScreening {
  std::vector<GridMinimum> minima;  // Lowest cost first.
  double step_b = 1.0;              // Grid steps in E_b and E_d.
  double step_d = 1.0;
  int num_points = 0;  // 0: the box spans too little phase for a grid.
  // Points whose exact cost the bounds of the compressed pass did not spare.
  int num_exact_points = 0;
};

// Finds the grid minima of the cost of state->problem at state->given's E_s
// (points with a non-finite cost are skipped): the compressed pass with its
// error bound at every point (RefinementProblem::ScreenCostsWithBound), the
// exact value pass (ScreenCost) only at the points the bounds cannot decide
// (candidate minima and their close neighbours). The minima and their costs
// are those of the exact pass at every point, less the points within 1.5
// cells of a 'known' minimum, which SolveFromGridMinima would not start
// from (they are not examined: no exact cost is spent on them).
GridScreening ScreenGrid(RefinementState* state,
                         const std::vector<Minimum>& known);

// Solves from up to kMaxGridStarts grid minima, lowest first, that are not
// within 1.5 cells of a minimum in 'minima' (including those it adds), and
// adds the new ones. Counts the solves in *num_starts.
void SolveFromGridMinima(RefinementState* state,
                         const GridScreening& grid,
                         std::vector<Minimum>* minima,
                         int* num_starts);

// The distinct minima of 'minima', lowest cost first.
std::vector<Minimum> DistinctMinima(std::vector<Minimum> minima);

}  // namespace odocal::internal

#endif  // ODOCAL_REFINE_GLOBAL_START_H_
