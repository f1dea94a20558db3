/*
 * Rotations as 3x3 column-major matrices (column j = rotated axis j) and their interpolation
 * between two poses, shared by the kinematic interpolation of the rim (core/sim.c) and of the
 * ground body (roads/ground.c): R(s) = R0 Exp(s Log(R0^T R1)), s in [0, 1].
 */
#ifndef RT_ROT3_H
#define RT_ROT3_H

#include <math.h>

/* C = A^T B */
static inline void rt_rot_tmul(const double A[9], const double B[9], double C[9])
{
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            C[3 * j + i] = A[3 * i] * B[3 * j] + A[3 * i + 1] * B[3 * j + 1] + A[3 * i + 2] * B[3 * j + 2];
}

/* C = A B */
static inline void rt_rot_mul(const double A[9], const double B[9], double C[9])
{
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            C[3 * j + i] = A[i] * B[3 * j] + A[3 + i] * B[3 * j + 1] + A[6 + i] * B[3 * j + 2];
}

/* rotation vector of R (angle < pi; near pi the axis from the symmetric part) */
static inline void rt_rot_log(const double R[9], double th[3])
{
    const double c = fmin(1.0, fmax(-1.0, 0.5 * (R[0] + R[4] + R[8] - 1.0)));
    const double a = acos(c);
    /* skew part: (R - R^T)/2 = sin(a) [axis]x ; column-major R[3 j + i] = R_ij */
    const double wx = 0.5 * (R[5] - R[7]), wy = 0.5 * (R[6] - R[2]), wz = 0.5 * (R[1] - R[3]);
    const double s = sin(a);
    const double f = a < 1e-8 ? 1.0 : a / s;
    th[0] = f * wx, th[1] = f * wy, th[2] = f * wz;
}

/* R = Exp([th]x) (Rodrigues) */
static inline void rt_rot_exp(const double th[3], double R[9])
{
    const double a = sqrt(th[0] * th[0] + th[1] * th[1] + th[2] * th[2]);
    const double s = a < 1e-8 ? 1.0 - a * a / 6.0 : sin(a) / a;
    const double c = a < 1e-8 ? 0.5 - a * a / 24.0 : (1.0 - cos(a)) / (a * a);
    const double x = th[0], y = th[1], z = th[2];
    R[0] = 1 - c * (y * y + z * z), R[3] = -s * z + c * x * y, R[6] = s * y + c * x * z;
    R[1] = s * z + c * x * y, R[4] = 1 - c * (x * x + z * z), R[7] = -s * x + c * y * z;
    R[2] = -s * y + c * x * z, R[5] = s * x + c * y * z, R[8] = 1 - c * (x * x + y * y);
}

/* R(s) = R0 Exp(s Log(R0^T R1)) */
static inline void rt_rot_interp(const double R0[9], const double R1[9], double s, double R[9])
{
    double D[9], th[3], E[9];
    rt_rot_tmul(R0, R1, D);
    rt_rot_log(D, th);
    for (int k = 0; k < 3; ++k) th[k] *= s;
    rt_rot_exp(th, E);
    rt_rot_mul(R0, E, R);
}

/* cubic Hermite on [0, 1] with end values p0, p1 and end slopes h v0, h v1 (h the interval):
 * value and its time derivative (divided by h) */
static inline void rt_hermite(double p0, double v0, double p1, double v1, double h, double s, double *p, double *v)
{
    const double s2 = s * s, s3 = s2 * s;
    *p = (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * h * v0 + (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * h * v1;
    *v = h > 0 ? ((6 * s2 - 6 * s) * p0 + (3 * s2 - 4 * s + 1) * h * v0 + (-6 * s2 + 6 * s) * p1 + (3 * s2 - 2 * s) * h * v1) / h
               : v1;
}

#endif
