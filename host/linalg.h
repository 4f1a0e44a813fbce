/* linalg.h: column-major double matrices (linalg.c). */
#ifndef GLINT_LINALG_H
#define GLINT_LINALG_H
#include <stdbool.h>

#ifdef __cplusplus
extern "C" {
#endif

void glint__mat4_mul(const double a[16], const double b[16], double out[16]);
/* false when m is singular or not finite */
bool glint__mat4_invert(const double m[16], double out[16]);
/* inverse transpose of the upper 3x3 of m, as a column-major 3x3; false if singular */
bool glint__normal_matrix(const double m[16], double out[9]);

#ifdef __cplusplus
}
#endif
#endif
