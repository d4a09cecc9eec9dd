/* CVODE (SUNDIALS 6.4, Debian bookworm libsundials-dev) driver for the
 * asymptotic soft-lubrication model, Eq. (tdirect) of Salez & Mahadevan (2015),
 * in the closed-form explicit form M(Delta) y'' = f (see problem.py, which is
 * the reference text of these equations; the two must stay identical).
 *
 * Reads jobs from stdin, one per line:
 *   name method alpha xi kappa eps d0 x0 th0 dd0 xd0 td0 t_end rtol atol min_time_s
 * method is "bdf" (CV_BDF, Newton with dense LU and difference-quotient
 * Jacobian: what a user gets without writing a Jacobian) or "adams" (CV_ADAMS
 * with the fixed-point nonlinear solver, the non-stiff setting).
 * For each job prints one JSON line: stop reason, final state, statistics and
 * the mean wall time per trajectory over a batch of repeats lasting at least
 * min_time_s (the solver memory is created once and CVodeReInit-ed for each
 * repeat, which favours CVODE slightly).
 */
#include <cvode/cvode.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdio.h>
#include <string.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>
#include <time.h>

typedef struct {
  double xi, kappa, eps, cosa, sina;
  double c_mz, c_lift, c_a, c_x0, c_x1, c_t0, c_t1, g_x;
  double delta_c1, delta_ct, inv_eps;
} Model;

static int rhs(sunrealtype t, N_Vector yv, N_Vector ydot, void *user) {
  (void)t;
  const Model *m = (const Model *)user;
  const double *y = N_VGetArrayPointer(yv);
  double *f = N_VGetArrayPointer(ydot);
  double d = y[0], dd = y[3], xd = y[4], td = y[5];
  /* A stage below the wall: ask CVODE to retry with a smaller step. */
  if (!(d > 0.0)) return 1;
  double sd = sqrt(d), d15 = d * sd, d25 = d15 * d, d35 = d25 * d, d45 = d35 * d;
  double m_z = 1.0 - m->c_mz / d35;
  double w = td - xd;
  double f_z = -m->xi * dd / d15 - m->c_lift * (21.0 * dd * dd / d45 - w * w / d35) - m->cosa;
  double a = m->c_a / d25;
  double f_x = -m->c_x0 * xd / sd - m->c_x1 * (4.75 * dd * xd - dd * td) / d35 + m->g_x;
  double f_t = -m->c_t0 * td / sd - m->c_t1 * (4.75 * dd * td - dd * xd) / d35;
  double det = 1.0 - 3.0 * a;
  f[0] = dd;
  f[1] = xd;
  f[2] = td;
  f[3] = f_z / m_z;
  f[4] = ((1.0 - 2.0 * a) * f_x - a * f_t) / det;
  f[5] = ((1.0 - a) * f_t - 2.0 * a * f_x) / det;
  for (int i = 3; i < 6; i++)
    if (!isfinite(f[i])) return 1;
  return 0;
}

/* Same windows as problem.py: a singular height counts as reached within these
 * relative distances (the acceleration diverges there, no solver can step onto
 * it); the arrival time is extrapolated from the stop by compare.py. */
#define SINGULAR_RTOL_NORMAL 1e-7
#define SINGULAR_RTOL_TANGENTIAL 1e-4

/* Roots: |Delta - Delta_c1| within SINGULAR_RTOL_NORMAL or crossing Delta_c1, the same
 * for Delta_ct (kappa > 0 only), Delta, Delta - 1/eps. */
static int roots(sunrealtype t, N_Vector yv, sunrealtype *g, void *user) {
  (void)t;
  const Model *m = (const Model *)user;
  double d = N_VGetArrayPointer(yv)[0];
  int i = 0;
  if (m->kappa > 0.0) {
    g[i++] = fabs(d - m->delta_c1) - SINGULAR_RTOL_NORMAL * m->delta_c1;
    g[i++] = d - m->delta_c1; /* the crossing: a BDF step can jump the window */
    g[i++] = fabs(d - m->delta_ct) - SINGULAR_RTOL_TANGENTIAL * m->delta_ct;
    g[i++] = d - m->delta_ct;
  }
  g[i++] = d;
  g[i++] = d - m->inv_eps;
  return 0;
}

/* A cap on accepted steps so that a solver stuck at a singularity fails in
 * seconds rather than minutes (softlub's own cap is 10^7). */
#define MAX_STEPS 1000000

static char last_error[512];
static void quiet(int code, const char *module, const char *function, char *msg, void *data) {
  (void)data;
  snprintf(last_error, sizeof last_error, "%s %s (%d): %s", module, function, code, msg);
}

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static void json_string(const char *s) {
  putchar('"');
  for (; *s; s++) {
    if (*s == '"' || *s == '\\') putchar('\\');
    if ((unsigned char)*s >= 0x20) putchar(*s);
  }
  putchar('"');
}

int main(void) {
  SUNContext ctx;
  if (SUNContext_Create(NULL, &ctx) != 0) return 2;
  char line[1024];
  while (fgets(line, sizeof line, stdin)) {
    char name[128], method[16];
    double alpha, y0[6], t_end, rtol, atol, min_time;
    Model m;
    int n = sscanf(line, "%127s %15s %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf", name,
                   method, &alpha, &m.xi, &m.kappa, &m.eps, &y0[0], &y0[1], &y0[2], &y0[3], &y0[4],
                   &y0[5], &t_end, &rtol, &atol, &min_time);
    if (n != 16) {
      fprintf(stderr, "bad job line: %s", line);
      return 2;
    }
    m.cosa = cos(alpha);
    m.sina = sin(alpha);
    m.c_mz = 15.0 / 8.0 * m.kappa * m.xi;
    m.c_lift = m.kappa * m.xi / 4.0;
    m.c_a = m.kappa * m.eps * m.xi / 12.0;
    m.c_x0 = 2.0 * m.eps * m.xi / 3.0;
    m.c_x1 = m.kappa * m.eps * m.xi / 6.0;
    m.c_t0 = 4.0 * m.eps * m.xi / 3.0;
    m.c_t1 = m.kappa * m.eps * m.xi / 3.0;
    m.g_x = sqrt(m.eps / 2.0) * m.sina;
    m.delta_c1 = m.kappa > 0 ? pow(15.0 * m.kappa * m.xi / 8.0, 2.0 / 7.0) : 0.0;
    m.delta_ct = m.kappa > 0 ? pow(m.kappa * m.eps * m.xi / 4.0, 2.0 / 5.0) : 0.0;
    m.inv_eps = 1.0 / m.eps;
    int nroots = m.kappa > 0 ? 6 : 2;
    const char *root_names4[] = {"singularity", "singularity", "singularity_tangential",
                                 "singularity_tangential", "contact", "lubrication_lost"};
    const char *root_names2[] = {"contact", "lubrication_lost"};
    const char **root_names = m.kappa > 0 ? root_names4 : root_names2;

    int bdf = strcmp(method, "bdf") == 0;
    N_Vector y = N_VNew_Serial(6, ctx);
    double *yd = N_VGetArrayPointer(y);
    memcpy(yd, y0, sizeof y0);
    void *mem = CVodeCreate(bdf ? CV_BDF : CV_ADAMS, ctx);
    SUNMatrix A = NULL;
    SUNLinearSolver LS = NULL;
    SUNNonlinearSolver NLS = NULL;
    CVodeSetErrHandlerFn(mem, quiet, NULL);
    CVodeInit(mem, rhs, 0.0, y);
    CVodeSStolerances(mem, rtol, atol);
    CVodeSetUserData(mem, &m);
    CVodeSetMaxNumSteps(mem, MAX_STEPS);
    CVodeSetStopTime(mem, t_end);
    CVodeRootInit(mem, nroots, roots);
    if (bdf) {
      A = SUNDenseMatrix(6, 6, ctx);
      LS = SUNLinSol_Dense(y, A, ctx);
      CVodeSetLinearSolver(mem, LS, A);
    } else {
      NLS = SUNNonlinSol_FixedPoint(y, 0, ctx);
      CVodeSetNonlinearSolver(mem, NLS);
    }

    int flag = 0, reps = 0, rootsfound[6] = {0};
    double t = 0.0, t0 = now(), elapsed = 0.0;
    do {
      if (reps > 0) {
        memcpy(yd, y0, sizeof y0);
        CVodeReInit(mem, 0.0, y);
        CVodeSetStopTime(mem, t_end);
      }
      last_error[0] = 0;
      flag = CVode(mem, t_end, y, &t, CV_NORMAL);
      reps++;
      elapsed = now() - t0;
    } while (elapsed < min_time && flag >= 0);
    long nsteps = 0, nfe = 0, nfels = 0, nje = 0;
    CVodeGetNumSteps(mem, &nsteps);
    CVodeGetNumRhsEvals(mem, &nfe);
    if (bdf) {
      CVodeGetNumLinRhsEvals(mem, &nfels);
      CVodeGetNumJacEvals(mem, &nje);
    }
    const char *stop = "end_time";
    if (flag == CV_ROOT_RETURN) {
      CVodeGetRootInfo(mem, rootsfound);
      stop = "root";
      for (int i = 0; i < nroots; i++)
        if (rootsfound[i]) stop = root_names[i];
    }
    printf("{\"tool\":\"cvode\",\"method\":");
    json_string(method);
    printf(",\"problem\":");
    json_string(name);
    printf(",\"rtol\":%.3e,\"atol\":%.3e", rtol, atol);
    if (flag < 0) {
      printf(",\"ok\":false,\"error\":");
      json_string(last_error[0] ? last_error : "CVode failed");
      printf(",\"t\":%.17g", t);
    } else {
      printf(",\"ok\":true,\"stop\":\"%s\",\"t\":%.17g,\"y\":[", stop, t);
      for (int i = 0; i < 6; i++) printf("%s%.17g", i ? "," : "", yd[i]);
      printf("]");
    }
    printf(",\"steps\":%ld,\"rhs_evals\":%ld,\"jac_evals\":%ld,\"time_s\":%.9g,\"repeats\":%d}\n",
           nsteps, nfe + nfels, nje, elapsed / reps, reps);
    fflush(stdout);
    N_VDestroy(y);
    if (LS) SUNLinSolFree(LS);
    if (A) SUNMatDestroy(A);
    if (NLS) SUNNonlinSolFree(NLS);
    CVodeFree(&mem);
  }
  SUNContext_Free(&ctx);
  return 0;
}
