/* twp_soft: converts a spring-damper (SI) into ODE's ERP/CFM for one step size. */
#ifndef TWP_SOFT_H
#define TWP_SOFT_H

typedef struct twp_soft {
  double erp; /* 1, error reduction parameter, 0..1 */
  double cfm; /* m/(N s) in ODE's velocity-impulse units: 1 / (h kp + kd) */
} twp_soft;

/* ERP = h kp / (h kp + kd), CFM = 1 / (h kp + kd) for step h (s), stiffness
 * kp (N/m) and damping kd (N s/m); a constraint so softened acts as the
 * spring-damper kp, kd (implicitly integrated). Returns 0, or TWB_EINVAL (out
 * untouched) when out is NULL, h <= 0, kp < 0, kd < 0, h kp + kd == 0 or any
 * is not finite. */
int twp_soft_from_spring(double h, double kp, double kd, twp_soft *out);

#endif
