// `rayform example`: the architecture's worked example, step by step.
#pragma once

#include <iosfwd>

namespace rayform::tools {

/// Prints the worked example (unit sphere, Sc(3,2,1), Rz 45°, Tr(−3,1,0); ray (3,4,0)+t(−2,−1,0)):
/// both matrices, the object-space ray, t in both spaces, the points, and the normal by the
/// inverse transpose beside the normal by M with the angle between them.
void print_worked_example(std::ostream& out);

}  // namespace rayform::tools
