// CVODE (SUNDIALS 6.x) behind the Integrator interface. Each inter-event interval is a fresh
// initial-value problem because the held discrete state changes the right-hand side
// discontinuously at every event instant: CVodeReInit restarts the BDF history there and
// CVodeSetStopTime keeps the solver from stepping past the instant.
#include <cmath>
#include <cstring>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <fmt/format.h>

#include "emaphm/core/error.h"
#include "emaphm/sim/integrators.h"

namespace emaphm::sim {

namespace {

class CvodeIntegrator final : public Integrator {
 public:
  CvodeIntegrator(const System& system, const IntegratorOptions& options)
      : system_(system), n_(system.num_continuous_states()) {
    EMAPHM_CHECK(SUNContext_Create(nullptr, &sun_) == 0, "SUNContext_Create failed");
    y_ = N_VNew_Serial(n_, sun_);
    EMAPHM_CHECK(y_ != nullptr, "N_VNew_Serial failed");
    N_VConst(0.0, y_);
    mem_ = CVodeCreate(CV_BDF, sun_);
    EMAPHM_CHECK(mem_ != nullptr, "CVodeCreate failed");
    EMAPHM_CHECK(CVodeInit(mem_, &CvodeIntegrator::Rhs, 0.0, y_) == CV_SUCCESS, "CVodeInit");
    EMAPHM_CHECK(CVodeSStolerances(mem_, options.rtol, options.atol) == CV_SUCCESS, "tolerances");
    EMAPHM_CHECK(CVodeSetUserData(mem_, this) == CV_SUCCESS, "CVodeSetUserData");
    EMAPHM_CHECK(CVodeSetMaxNumSteps(mem_, options.max_steps_per_interval) == CV_SUCCESS,
                 "CVodeSetMaxNumSteps");
    a_ = SUNDenseMatrix(n_, n_, sun_);
    ls_ = SUNLinSol_Dense(y_, a_, sun_);
    EMAPHM_CHECK(a_ != nullptr && ls_ != nullptr, "dense linear solver");
    EMAPHM_CHECK(CVodeSetLinearSolver(mem_, ls_, a_) == CV_SUCCESS, "CVodeSetLinearSolver");
  }
  ~CvodeIntegrator() override {
    CVodeFree(&mem_);
    SUNLinSolFree(ls_);
    SUNMatDestroy(a_);
    N_VDestroy(y_);
    SUNContext_Free(&sun_);
  }
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  bool Advance(const Context& context, double t0, double t1, double* x) override {
    context_ = &context;
    double* y = N_VGetArrayPointer(y_);
    std::memcpy(y, x, sizeof(double) * static_cast<std::size_t>(n_));
    if (CVodeReInit(mem_, t0, y_) != CV_SUCCESS) {
      error_ = "CVodeReInit failed";
      return false;
    }
    CVodeSetStopTime(mem_, t1);
    double tret = t0;
    const int flag = CVode(mem_, t1, y_, &tret, CV_NORMAL);
    if (flag < 0) {
      error_ = fmt::format("CVODE failed with flag {} at t = {:.9g} s", flag, tret);
      return false;
    }
    std::memcpy(x, y, sizeof(double) * static_cast<std::size_t>(n_));
    return true;
  }

 private:
  static int Rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) {
    auto* self = static_cast<CvodeIntegrator*>(user_data);
    self->system_.CalcDerivativesUnchecked(*self->context_, t, N_VGetArrayPointer(y),
                                           N_VGetArrayPointer(ydot));
    ++self->evaluations_;
    const double* yd = N_VGetArrayPointer(ydot);
    for (int i = 0; i < self->n_; ++i) {
      if (!std::isfinite(yd[i])) return 1;  // recoverable: CVODE retries with a smaller step
    }
    return 0;
  }

  const System& system_;
  int n_;
  const Context* context_ = nullptr;
  SUNContext sun_ = nullptr;
  N_Vector y_ = nullptr;
  void* mem_ = nullptr;
  SUNMatrix a_ = nullptr;
  SUNLinearSolver ls_ = nullptr;
};

}  // namespace

std::unique_ptr<Integrator> MakeCvodeIntegrator(const System& system,
                                                const IntegratorOptions& options) {
  return std::make_unique<CvodeIntegrator>(system, options);
}

}  // namespace emaphm::sim
