#include "shorten_fibre_helpers.h"

// The default stimulus elicits exactly one action potential per firing at 64 and 128 points per mm
// (SPEC.md section 5 Decision; 2..32 are in the quick test). Wrong if the default stimulus were too
// weak for fine grids (diffusion drains a small stimulated region) or strong enough to re-excite.
TEST(ShortenFibreLong, OneActionPotentialPerFiringFine)
{
  one_action_potential_per_firing({64, 128});
}
