// Host instances of one kernel header (SM_INSTANCE_HEADER, a quoted file name) in both host
// namespaces, double and float, after walk_host.h's instances of the headers it builds on. No
// include guard: each includer names its header, includes this file, and undefines the name.
#ifndef SM_INSTANCE_HEADER
#error "define SM_INSTANCE_HEADER before including walk_instances.h"
#endif

namespace spacemesh::kernel_double {
#define SM_REAL double
#include SM_INSTANCE_HEADER
#undef SM_REAL
}  // namespace spacemesh::kernel_double

namespace spacemesh::kernel_float {
#define SM_REAL float
#include SM_INSTANCE_HEADER
#undef SM_REAL
}  // namespace spacemesh::kernel_float
