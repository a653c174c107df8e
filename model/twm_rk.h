/* twm_rk: Dormand and Prince's explicit Runge-Kutta 5(4) pair for the
 * model's small non-stiff systems (the tilt, the free body on its tyres):
 * step-size control on the embedded error, the continuous extension of
 * order 4, steps cut at the crossings of root functions. Why by hand: on
 * systems this small CVODE is mostly its own bookkeeping (Debian's build is
 * unoptimised, docs/twin.md), and a one-step method keeps no history, so a
 * kink in the right-hand side (a tyre landing, a joint stopping) needs a
 * step that ends there and nothing more. Coefficients: Hairer, Norsett and
 * Wanner, Solving ODEs I, II.5 (dopri5). No globals; not thread-safe per
 * twm_rk. */
#ifndef TWM_RK_H
#define TWM_RK_H

#define TWM_RK_MAXN 16    /* most states */
#define TWM_RK_MAXROOTS 4 /* most root functions */
#define TWM_RK_STAGES 7

/* y' = f(t, y) into f (when f is not NULL) and the root functions g(t, y)
 * into g (when g is not NULL). Returns 0 or a negative TWB_E* code (the run
 * stops with it). */
typedef int (*twm_rk_fn)(double t, const double *y, double *f, double *g, void *user);

/* Root function j alone at (t, y) into *gj, as fn would set g[j]: what
 * locating one crossing asks for. Returns as fn. */
typedef int (*twm_rk_root_fn)(double t, const double *y, int j, double *gj, void *user);

typedef struct twm_rk_problem {
  int n;                        /* states, 1..TWM_RK_MAXN */
  int nroots;                   /* root functions, 0..TWM_RK_MAXROOTS */
  int dir[TWM_RK_MAXROOTS];     /* -1: a root where g falls through 0; 0: either way */
  twm_rk_fn fn;                 /* required */
  twm_rk_root_fn root;          /* optional: locating a crossing calls fn without it */
  void *user;                   /* passed to fn and root */
  double rtol;                  /* 1, relative tolerance (> 0) */
  double atol[TWM_RK_MAXN];     /* absolute tolerance per state (> 0), its units */
  double hmax;                  /* largest step (> 0), s */
  long max_steps;               /* accepted steps allowed over the run */
} twm_rk_problem;

/* The integrator's state: the last accepted step, from t0 to t (its
 * interpolant), and the point t with its derivative and roots. */
typedef struct twm_rk {
  const twm_rk_problem *p;
  double t, y[TWM_RK_MAXN], f[TWM_RK_MAXN], g[TWM_RK_MAXROOTS];
  double t0, h_done, r[5][TWM_RK_MAXN]; /* the interpolant of [t0, t] */
  double h;                             /* the next step to try */
  int rejected;                         /* the last try was rejected: no growth next */
  long steps;                           /* accepted steps */
} twm_rk;

/* Starts at (t, y0) (fn called twice: at the start and for the first step's
 * size). Returns 0, TWB_EINVAL (bad problem) or fn's code. */
int twm_rk_start(twm_rk *r, const twm_rk_problem *p, double t, const double *y0);

/* One accepted step, ending at t_stop (> r->t) at the latest and cut at the
 * first root that crosses in it (in its direction); r->t, y, f, g are the
 * step's end. fired[j] (when not NULL) says which roots crossed by then.
 * A t_stop within rounding of r->t is reached without a step.
 * Returns 0, TWB_ESOLVER (too many steps, a step too small) or fn's code. */
int twm_rk_step(twm_rk *r, double t_stop, int *fired);

/* y at t within the last step (r->t0 <= t <= r->t), from its interpolant. */
void twm_rk_dense(const twm_rk *r, double t, double *y);

#endif
