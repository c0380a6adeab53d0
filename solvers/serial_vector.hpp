#pragma once
// SUNDIALS' serial N_Vector with its arithmetic compiled by us.
//
// Debian 12's SUNDIALS 6.4.1 libraries are built without optimization (every local lives on
// the stack: `objdump -d libsundials_nvecserial.so`). On this project's 26-element states the
// vector operations CVODE and KINSOL call per step were ~45 % of a taxi run. A vector made here
// is an ordinary NVECTOR_SERIAL (same content, N_VGetArrayPointer, clone, destroy), with the
// operations the integrators call per step replaced through its ops table — the extension point
// SUNDIALS documents for user vectors. Each replacement does the same floating-point operations
// in the same order as the library's own (its special cases of N_VLinearSum included), so the
// results are bit for bit those of N_VNew_Serial (tests/test_serial_vector.cpp); clones inherit
// the table.
#include <nvector/nvector_serial.h>

namespace taxi::solvers {

// N_VNew_Serial(length, ctx) with the compiled operations; nullptr if SUNDIALS fails to allocate.
N_Vector new_serial_vector(sunindextype length, SUNContext ctx);

}  // namespace taxi::solvers
