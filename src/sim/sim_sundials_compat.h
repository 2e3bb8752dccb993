/* The few places where SUNDIALS 6.4 and 7.x differ for the sim layer, kept
 * in one header so that sim_integrator.c builds against either from one source.
 *
 *   context   6: SUNContext_Create(void *comm, ...), comm = NULL
 *             7: SUNContext_Create(SUNComm comm, ...), comm = SUN_COMM_NULL
 *   errors    6: CVodeSetErrHandlerFn(mem, fn(code, module, function, msg, ud), ud)
 *             7: CVodeSetErrHandlerFn is gone; handlers live on the context
 *                (SUNContext_PushErrHandler, fn(line, function, file, msg,
 *                code, ud, ctx)).  The context starts with a handler that
 *                logs to stderr, and its logger prints CVODE's warnings to
 *                stdout: both are removed, since the library never prints
 *                (the error message reaches the caller through our handler).
 *
 * Only the API that sim_integrator.c uses is covered.  Versions below 6.4 are refused
 * here as well as by the build. */
#ifndef SS_SUNDIALS_COMPAT_H
#define SS_SUNDIALS_COMPAT_H

#include <cvode/cvode.h>
#include <sundials/sundials_config.h>
#include <sundials/sundials_context.h>

#if !defined(SUNDIALS_VERSION_MAJOR) || SUNDIALS_VERSION_MAJOR < 6 || \
    (SUNDIALS_VERSION_MAJOR == 6 && SUNDIALS_VERSION_MINOR < 4)
#error "stickslip needs SUNDIALS 6.4 or newer"
#endif

#define SS_SUNDIALS_7 (SUNDIALS_VERSION_MAJOR >= 7)

/* Creates a serial (no MPI communicator) context; 0 on success. */
static inline int ss_sun_context_create(SUNContext *out) {
#if SS_SUNDIALS_7
  return SUNContext_Create(SUN_COMM_NULL, out) != SUN_SUCCESS;
#else
  return SUNContext_Create(NULL, out) != 0;
#endif
}

/* SS_SUN_ERR_HANDLER(name, function, msg, ud) { body } defines an error
 * handler `name` of the signature this SUNDIALS expects; the body sees the
 * reporting function's name, the message and the user pointer only. */
#if SS_SUNDIALS_7
#define SS_SUN_ERR_HANDLER(name, function, msg, ud)                                          \
  static void name##_body(const char *function, const char *msg, void *ud);                  \
  static void name(int line_, const char *function_, const char *file_, const char *msg_,    \
                   SUNErrCode code_, void *ud_, SUNContext sun_) {                           \
    (void)line_, (void)file_, (void)code_, (void)sun_;                                       \
    name##_body(function_ ? function_ : "?", msg_ ? msg_ : SUNGetErrMsg(code_), ud_);         \
  }                                                                                          \
  static void name##_body(const char *function, const char *msg, void *ud)
#else
#define SS_SUN_ERR_HANDLER(name, function, msg, ud)                                          \
  static void name##_body(const char *function, const char *msg, void *ud);                  \
  static void name(int code_, const char *module_, const char *function_, char *msg_,        \
                   void *ud_) {                                                              \
    (void)code_, (void)module_;                                                              \
    name##_body(function_ ? function_ : "?", msg_ ? msg_ : "?", ud_);                         \
  }                                                                                          \
  static void name##_body(const char *function, const char *msg, void *ud)
#endif

/* Routes the errors of CVODE instance `mem` (created on context `sun`) to
 * `fn` (defined with SS_SUN_ERR_HANDLER) with user pointer `ud`, and nowhere
 * else; 0 on success.  In 7 the handler belongs to the context, so a context
 * must serve one CVODE instance only (as in sim_integrator.c). */
#if SS_SUNDIALS_7
#define ss_sun_set_err_handler(sun, mem, fn, ud)                                             \
  ((void)(mem), SUNContext_ClearErrHandlers(sun) != SUN_SUCCESS ||                           \
                    SUNContext_PushErrHandler(sun, fn, ud) != SUN_SUCCESS ||                 \
                    SUNContext_SetLogger(sun, NULL) != SUN_SUCCESS)
#else
#define ss_sun_set_err_handler(sun, mem, fn, ud)                                             \
  ((void)(sun), CVodeSetErrHandlerFn(mem, fn, ud) != CV_SUCCESS)
#endif

#endif
