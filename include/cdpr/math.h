/* cdpr/math.h — small fixed-size linear algebra for the whole library.
 *
 * Conventions (every module follows them):
 *  - SI units everywhere, angles in radians.
 *  - World frame: right-handed, z up, gravity along -z by default.
 *  - Platform (tool) frame: fixed to the platform, origin at its reference point; R maps
 *    platform-frame vectors to the world frame: v_world = R v_platform.
 *  - Reported angles are Tait-Bryan z-y'-x'' (yaw, pitch, roll): R = Rz(yaw) Ry(pitch) Rx(roll).
 *  - Quaternions are unit, scalar first (w, x, y, z), Hamilton product.
 *  - mat3 is stored row-major: m[3*row + col].
 * Everything is passed by value and inline; nothing here allocates.
 */
#ifndef CDPR_MATH_H
#define CDPR_MATH_H

#include <math.h>

#ifdef __cplusplus
extern "C" {
#endif

/** pi, the one copy of the library. */
#define CDPR_PI 3.14159265358979323846
/** Radians per degree. */
#define CDPR_DEG (CDPR_PI / 180.0)

/** A 3-vector in some frame stated by its user. */
typedef struct cdpr_vec3 { double x, y, z; } cdpr_vec3;
/** A 3x3 matrix, row-major. */
typedef struct cdpr_mat3 { double m[9]; } cdpr_mat3;
/** A unit quaternion, scalar first. */
typedef struct cdpr_quat { double w, x, y, z; } cdpr_quat;

/** Builds a vector from its components. */
static inline cdpr_vec3 cdpr_v3(double x, double y, double z) { cdpr_vec3 v = {x, y, z}; return v; }
/** a + b. */
static inline cdpr_vec3 cdpr_v3_add(cdpr_vec3 a, cdpr_vec3 b) { return cdpr_v3(a.x + b.x, a.y + b.y, a.z + b.z); }
/** a - b. */
static inline cdpr_vec3 cdpr_v3_sub(cdpr_vec3 a, cdpr_vec3 b) { return cdpr_v3(a.x - b.x, a.y - b.y, a.z - b.z); }
/** s a. */
static inline cdpr_vec3 cdpr_v3_scale(cdpr_vec3 a, double s) { return cdpr_v3(s * a.x, s * a.y, s * a.z); }
/** a + s b. */
static inline cdpr_vec3 cdpr_v3_axpy(cdpr_vec3 a, double s, cdpr_vec3 b) { return cdpr_v3(a.x + s * b.x, a.y + s * b.y, a.z + s * b.z); }
/** Dot product. */
static inline double cdpr_v3_dot(cdpr_vec3 a, cdpr_vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
/** Cross product a x b. */
static inline cdpr_vec3 cdpr_v3_cross(cdpr_vec3 a, cdpr_vec3 b)
{
    return cdpr_v3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}
/** Euclidean norm. */
static inline double cdpr_v3_norm(cdpr_vec3 a) { return sqrt(cdpr_v3_dot(a, a)); }
/** Component i (0, 1, 2). */
static inline double cdpr_v3_get(cdpr_vec3 a, int i) { return i == 0 ? a.x : (i == 1 ? a.y : a.z); }

/** The identity matrix. */
static inline cdpr_mat3 cdpr_m3_identity(void)
{
    cdpr_mat3 r = {{1, 0, 0, 0, 1, 0, 0, 0, 1}};
    return r;
}
/** M v. */
static inline cdpr_vec3 cdpr_m3_mul_v(cdpr_mat3 M, cdpr_vec3 v)
{
    const double *m = M.m;
    return cdpr_v3(m[0] * v.x + m[1] * v.y + m[2] * v.z, m[3] * v.x + m[4] * v.y + m[5] * v.z,
                   m[6] * v.x + m[7] * v.y + m[8] * v.z);
}
/** M^T v. */
static inline cdpr_vec3 cdpr_m3_tmul_v(cdpr_mat3 M, cdpr_vec3 v)
{
    const double *m = M.m;
    return cdpr_v3(m[0] * v.x + m[3] * v.y + m[6] * v.z, m[1] * v.x + m[4] * v.y + m[7] * v.z,
                   m[2] * v.x + m[5] * v.y + m[8] * v.z);
}
/** A B. */
static inline cdpr_mat3 cdpr_m3_mul(cdpr_mat3 A, cdpr_mat3 B)
{
    cdpr_mat3 C;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            C.m[3 * i + j] = A.m[3 * i] * B.m[j] + A.m[3 * i + 1] * B.m[3 + j] + A.m[3 * i + 2] * B.m[6 + j];
    return C;
}
/** A^T. */
static inline cdpr_mat3 cdpr_m3_transpose(cdpr_mat3 A)
{
    cdpr_mat3 T = {{A.m[0], A.m[3], A.m[6], A.m[1], A.m[4], A.m[7], A.m[2], A.m[5], A.m[8]}};
    return T;
}
/** Determinant. */
static inline double cdpr_m3_det(cdpr_mat3 A)
{
    const double *m = A.m;
    return m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) + m[2] * (m[3] * m[7] - m[4] * m[6]);
}
/** Inverse; the caller guarantees det != 0. */
static inline cdpr_mat3 cdpr_m3_inverse(cdpr_mat3 A)
{
    const double *m = A.m;
    double d = 1.0 / cdpr_m3_det(A);
    cdpr_mat3 r = {{(m[4] * m[8] - m[5] * m[7]) * d, (m[2] * m[7] - m[1] * m[8]) * d, (m[1] * m[5] - m[2] * m[4]) * d,
                    (m[5] * m[6] - m[3] * m[8]) * d, (m[0] * m[8] - m[2] * m[6]) * d, (m[2] * m[3] - m[0] * m[5]) * d,
                    (m[3] * m[7] - m[4] * m[6]) * d, (m[1] * m[6] - m[0] * m[7]) * d, (m[0] * m[4] - m[1] * m[3]) * d}};
    return r;
}

/** The rotation R = Rz(yaw) Ry(pitch) Rx(roll). */
static inline cdpr_mat3 cdpr_m3_from_rpy(double roll, double pitch, double yaw)
{
    double cr = cos(roll), sr = sin(roll), cp = cos(pitch), sp = sin(pitch), cy = cos(yaw), sy = sin(yaw);
    cdpr_mat3 R = {{cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,
                    sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,
                    -sp, cp * sr, cp * cr}};
    return R;
}
/** Tait-Bryan z-y'-x'' angles of R: out[0] roll, out[1] pitch in [-pi/2, pi/2], out[2] yaw. */
static inline void cdpr_m3_to_rpy(cdpr_mat3 R, double out[3])
{
    const double *m = R.m;
    double sp = -m[6];
    sp = sp > 1.0 ? 1.0 : (sp < -1.0 ? -1.0 : sp);
    out[1] = asin(sp);
    out[0] = atan2(m[7], m[8]);
    out[2] = atan2(m[3], m[0]);
}

/** Quaternion from Tait-Bryan angles (same convention as cdpr_m3_from_rpy). */
static inline cdpr_quat cdpr_q_from_rpy(double roll, double pitch, double yaw)
{
    double cr = cos(0.5 * roll), sr = sin(0.5 * roll), cp = cos(0.5 * pitch), sp = sin(0.5 * pitch);
    double cy = cos(0.5 * yaw), sy = sin(0.5 * yaw);
    cdpr_quat q = {cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
                   cr * cp * sy - sr * sp * cy};
    return q;
}
/** q / |q|. */
static inline cdpr_quat cdpr_q_normalize(cdpr_quat q)
{
    double n = sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
    cdpr_quat r = {q.w / n, q.x / n, q.y / n, q.z / n};
    return r;
}
/** Rotation matrix of a unit quaternion. */
static inline cdpr_mat3 cdpr_q_to_m3(cdpr_quat q)
{
    double w = q.w, x = q.x, y = q.y, z = q.z;
    cdpr_mat3 R = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),
                    2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
                    2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
    return R;
}
/** Time derivative of q for the body-frame angular velocity w: qdot = 1/2 q (0, w). */
static inline cdpr_quat cdpr_q_derivative(cdpr_quat q, cdpr_vec3 w)
{
    cdpr_quat d = {-0.5 * (q.x * w.x + q.y * w.y + q.z * w.z), 0.5 * (q.w * w.x + q.y * w.z - q.z * w.y),
                   0.5 * (q.w * w.y + q.z * w.x - q.x * w.z), 0.5 * (q.w * w.z + q.x * w.y - q.y * w.x)};
    return d;
}

/** Wraps an angle to (-pi, pi]. */
static inline double cdpr_wrap_angle(double a)
{
    const double two_pi = 2.0 * CDPR_PI;
    a = fmod(a, two_pi);
    if (a > CDPR_PI) a -= two_pi;
    if (a <= -CDPR_PI) a += two_pi;
    return a;
}

#ifdef __cplusplus
}
#endif
#endif
