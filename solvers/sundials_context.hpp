#pragma once
// RAII owner of a SUNDIALS context (one per solve; contexts are not shared between threads).
#include <sundials/sundials_context.h>

#include <stdexcept>

namespace taxi::solvers {

class SundialsContext {
 public:
  SundialsContext() {
    if (SUNContext_Create(nullptr, &ctx_) != 0) throw std::runtime_error("SUNContext_Create failed");
  }
  ~SundialsContext() { SUNContext_Free(&ctx_); }
  SundialsContext(const SundialsContext&) = delete;
  SundialsContext& operator=(const SundialsContext&) = delete;
  operator SUNContext() const { return ctx_; }  // NOLINT(google-explicit-constructor)

 private:
  SUNContext ctx_ = nullptr;
};

}  // namespace taxi::solvers
