/* model_fixture: the hand-checkable cases shared by the tests/model tests
 * (the rectangle of stability-measures.md, tolerances, vector asserts). */
#ifndef MODEL_FIXTURE_H
#define MODEL_FIXTURE_H

#include <math.h>
#include <string.h>

#include "twm_support.h"
#include "twb_math.h"

/* double[][3] as const double (*)[3] (C11 does not convert implicitly). */
#define CP3(x) ((const double(*)[3])(x))

/* Rectangle (+-2.0, +-1.3, 0) in clockwise order seen from above, starting
 * front-left: edge 0 front, 1 right (y = -1.3), 2 rear, 3 left. */
static const double RECT[4][3] = {{2.0, 1.3, 0.0}, {2.0, -1.3, 0.0}, {-2.0, -1.3, 0.0}, {-2.0, 1.3, 0.0}};
static const double RECT_COM[3] = {0.0, 0.0, 1.3};

/* Rotates the points p[0..n-1] by angle about the x axis (a cross slope). */
static inline void rotate_x(double p[][3], int n, double angle)
{
  double c = cos(angle), s = sin(angle);
  for (int k = 0; k < n; k++) {
    double y = p[k][1], z = p[k][2];
    p[k][1] = c * y - s * z;
    p[k][2] = s * y + c * z;
  }
}

#endif
