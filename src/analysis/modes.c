/* modes.c — linearisation of the plant at a static equilibrium and its modes (cdpr/modes.h). */
#include "cdpr/modes.h"

#include <complex.h>
#include <math.h>
#include <string.h>

#include "analysis/alg.h"
#include "cdpr/statics.h"

#define ND CDPR_MODES_MAX_DOF
#define NS (2 * ND)

cdpr_linearise_def cdpr_default_linearise_def(void)
{
    cdpr_linearise_def d = {1, 1};
    return d;
}

const char *cdpr_mode_coordinate_name(int k)
{
    static const char *const names[] = {"x", "y", "z", "roll", "pitch", "yaw", "damper"};
    return k >= 0 && k < ND ? names[k] : "?";
}

/* C_6 = -d(cable wrench about the CoM)/d(v_c, w_world): the viscous term of eq. 4 through the tower solve */
static int damping_matrix(const cdpr_model *m, cdpr_plant_work *w, const double *l0, cdpr_pose pose, double C[36])
{
    double y0[CDPR_NY];
    cdpr_plant_state_from_pose(m, pose, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), y0);
    cdpr_mat3 R = cdpr_q_to_m3(cdpr_q_normalize((cdpr_quat){y0[3], y0[4], y0[5], y0[6]}));
    cdpr_plant_inputs in = {l0, NULL, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0)};
    const double h = 1e-4; /* m/s, rad/s: the forces are linear in the rates, so only rounding matters */
    int bad = 0;
    for (int k = 0; k < 6; ++k) {
        double fp[6], fm[6];
        for (int sgn = -1; sgn <= 1; sgn += 2) {
            double y[CDPR_NY];
            memcpy(y, y0, sizeof y);
            if (k < 3) y[CDPR_Y_VEL + k] = sgn * h;
            else {
                cdpr_vec3 ww = cdpr_v3(k == 3 ? sgn * h : 0.0, k == 4 ? sgn * h : 0.0, k == 5 ? sgn * h : 0.0);
                cdpr_vec3 wb = cdpr_m3_tmul_v(R, ww);
                y[CDPR_Y_OMEGA] = wb.x;
                y[CDPR_Y_OMEGA + 1] = wb.y;
                y[CDPR_Y_OMEGA + 2] = wb.z;
            }
            bad |= cdpr_plant_forces(m, w, &in, y);
            double *f = sgn > 0 ? fp : fm;
            f[0] = w->force.x; f[1] = w->force.y; f[2] = w->force.z;
            f[3] = w->moment.x; f[4] = w->moment.y; f[5] = w->moment.z;
        }
        for (int i = 0; i < 6; ++i) C[6 * i + k] = -(fp[i] - fm[i]) / (2.0 * h);
    }
    for (int k = 0; k < 3; ++k) {
        C[7 * k] += m->damping_linear;        /* eq. 5: -D_t v_c */
        C[7 * (k + 3)] += m->damping_angular; /* eq. 5: -D_r w */
    }
    return bad;
}

/* Inverts the block-diagonal M into Minv (n x n). */
static void mass_inverse(int n, const double *M, double *Minv)
{
    memset(Minv, 0, sizeof(double) * (size_t)(n * n));
    for (int k = 0; k < 3; ++k) Minv[k * n + k] = 1.0 / M[k * n + k];
    cdpr_mat3 J;
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) J.m[3 * a + b] = M[(3 + a) * n + 3 + b];
    cdpr_mat3 Ji = cdpr_m3_inverse(J);
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) Minv[(3 + a) * n + 3 + b] = Ji.m[3 * a + b];
    if (n == 7) Minv[48] = 1.0 / M[48];
}

typedef struct eig_pick {
    double re, im;   /* the eigenvalue whose vector is used */
    double wn, zeta; /* natural frequency (rad/s), damping ratio */
    int rigid, over;
} eig_pick;

static void shape_of(const cdpr_model *m, const cdpr_linearisation *lin, const double complex *x, int have, eig_pick p,
                     cdpr_mode *md)
{
    int n = lin->n_dof;
    double xr[NS], xi[NS];
    for (int i = 0; i < n; ++i) {
        xr[i] = creal(x[i]);
        xi[i] = cimag(x[i]);
    }
    memset(md, 0, sizeof *md);
    md->frequency_hz = p.wn / (2.0 * CDPR_PI);
    md->damped_frequency_hz = p.over || p.rigid ? 0.0 : fabs(p.im) / (2.0 * CDPR_PI);
    md->damping_ratio = p.rigid ? (double)NAN : p.zeta;
    md->rigid_body = p.rigid;
    md->overdamped = p.over;
    if (!have) {
        md->dominant = -1;
        return;
    }
    /* the displacement part, made real by its largest component */
    int k = 0;
    double big = 0.0;
    for (int i = 0; i < n; ++i)
        if (hypot(xr[i], xi[i]) > big) { big = hypot(xr[i], xi[i]); k = i; }
    double cr = xr[k], ci = xi[k], c2 = cr * cr + ci * ci;
    double q[ND], qi[ND];
    for (int i = 0; i < n; ++i) {
        q[i] = (xr[i] * cr + xi[i] * ci) / c2;  /* real part of x_i / x_k */
        qi[i] = (xi[i] * cr - xr[i] * ci) / c2; /* imaginary part (non-proportional damping) */
        md->q_re[i] = q[i];
        md->q_im[i] = qi[i];
    }
    md->lambda_re = p.re;
    md->lambda_im = p.over || p.rigid ? 0.0 : fabs(p.im);
    /* kinetic energy shares Re(conj(x_i) (M x)_i) / x^H M x */
    double tot = 0.0, e[ND];
    for (int i = 0; i < n; ++i) {
        double mr = 0.0, mi = 0.0;
        for (int j = 0; j < n; ++j) {
            mr += lin->M[i * n + j] * q[j];
            mi += lin->M[i * n + j] * qi[j];
        }
        e[i] = q[i] * mr + qi[i] * mi;
        tot += e[i];
    }
    md->dominant = 0;
    for (int i = 0; i < n; ++i) {
        md->energy[i] = tot > 0.0 ? e[i] / tot : 0.0;
        if (md->energy[i] > md->energy[md->dominant]) md->dominant = i;
    }
    /* the platform origin: d(origin) = d(com) - dphi x (R com) */
    cdpr_mat3 R = cdpr_m3_from_rpy(lin->pose.rpy[0], lin->pose.rpy[1], lin->pose.rpy[2]);
    cdpr_vec3 rc = cdpr_m3_mul_v(R, m->platform.com);
    cdpr_vec3 d = cdpr_v3_sub(cdpr_v3(q[0], q[1], q[2]), cdpr_v3_cross(cdpr_v3(q[3], q[4], q[5]), rc));
    double s[ND] = {d.x, d.y, d.z, q[3], q[4], q[5], n == 7 ? q[6] : 0.0};
    double smax = 0.0;
    int ks = 0;
    for (int i = 0; i < ND; ++i)
        if (fabs(s[i]) > smax) { smax = fabs(s[i]); ks = i; }
    double sc = smax > 0.0 ? (s[ks] < 0.0 ? -1.0 : 1.0) / smax : 0.0;
    for (int i = 0; i < ND; ++i) md->shape[i] = s[i] * sc;
}

cdpr_status cdpr_linearise(const cdpr_model *m, cdpr_plant_work *w, const double *l0, cdpr_pose pose,
                           const cdpr_linearise_def *def, cdpr_linearisation *out)
{
    cdpr_linearise_def dd = def ? *def : cdpr_default_linearise_def();
    memset(out, 0, sizeof *out);
    cdpr_pose eq = pose;
    double rr = (double)NAN;
    if (dd.solve_equilibrium) {
        cdpr_status st = cdpr_static_equilibrium(m, w, l0, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), pose, &eq, &rr);
        out->pose = eq;
        out->relative_residual = rr;
        if (st != CDPR_OK) return CDPR_ERR_STATICS;
    } else {
        double res[6];
        cdpr_static_residual(m, w, l0, cdpr_v3(0, 0, 0), cdpr_v3(0, 0, 0), eq, res);
        double f = 0.0, weight = m->mass * cdpr_v3_norm(m->gravity);
        for (int k = 0; k < 6; ++k) f = fmax(f, fabs(res[k]));
        rr = f / (weight > 0.0 ? weight : 1.0);
    }
    out->pose = eq;
    out->relative_residual = rr;
    int n = (dd.with_damper && m->damper.enabled) ? 7 : 6;
    out->n_dof = n;
    double K6[36], C6[36];
    if (cdpr_static_stiffness(m, w, l0, eq, K6) != 0 || damping_matrix(m, w, l0, eq, C6) != 0)
        return CDPR_ERR_NONFINITE;
    for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j) {
            out->K[i * n + j] = K6[6 * i + j];
            out->C[i * n + j] = C6[6 * i + j];
        }
    /* mass: m I and the inertia about the CoM in world axes, R J R^T */
    cdpr_mat3 R = cdpr_m3_from_rpy(eq.rpy[0], eq.rpy[1], eq.rpy[2]);
    cdpr_mat3 Jw = cdpr_m3_mul(cdpr_m3_mul(R, m->inertia), cdpr_m3_transpose(R));
    for (int k = 0; k < 3; ++k) out->M[k * n + k] = m->mass;
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) out->M[(3 + a) * n + 3 + b] = Jw.m[3 * a + b];
    if (n == 7) {
        /* eq. 18: the damper's spring and dashpot act on theta = phi_d - e_z . phi, e_z the platform's axis */
        double e[7] = {0, 0, 0, R.m[2], R.m[5], R.m[8], -1.0};
        for (int a = 0; a < 7; ++a)
            for (int b = 0; b < 7; ++b) {
                out->K[a * n + b] += m->damper.stiffness * e[a] * e[b];
                out->C[a * n + b] += m->damper.damping * e[a] * e[b];
            }
        out->M[48] = m->damper.inertia;
    }
    double kmax = 0.0, asym = 0.0;
    for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j) {
            kmax = fmax(kmax, fabs(K6[6 * i + j]));
            asym = fmax(asym, fabs(K6[6 * i + j] - K6[6 * j + i]));
        }
    out->K_asymmetry = kmax > 0.0 ? asym / kmax : 0.0;
    for (int i = 0; i < n * n; ++i)
        if (!isfinite(out->K[i]) || !isfinite(out->C[i]) || !isfinite(out->M[i])) return CDPR_ERR_NONFINITE;

    /* the state matrix [0 I; -M^-1 K  -M^-1 C] */
    int ns = 2 * n;
    double Minv[ND * ND], A[NS * NS], Awork[NS * NS], wr[NS], wi[NS];
    mass_inverse(n, out->M, Minv);
    memset(A, 0, sizeof A);
    for (int i = 0; i < n; ++i) {
        A[i * ns + n + i] = 1.0;
        for (int j = 0; j < n; ++j) {
            double sk = 0.0, sc = 0.0;
            for (int k = 0; k < n; ++k) {
                sk += Minv[i * n + k] * out->K[k * n + j];
                sc += Minv[i * n + k] * out->C[k * n + j];
            }
            A[(n + i) * ns + j] = -sk;
            A[(n + i) * ns + n + j] = -sc;
        }
    }
    memcpy(Awork, A, sizeof(double) * (size_t)(ns * ns));
    if (cda_eigenvalues(ns, Awork, wr, wi) != 0) return CDPR_ERR_SOLVER;
    double lmax = 0.0;
    for (int i = 0; i < ns; ++i) lmax = fmax(lmax, hypot(wr[i], wi[i]));
    double zero = 1e-6 * lmax;
    /* one mode per conjugate pair; real eigenvalues (overdamped, rigid-body) paired by magnitude */
    eig_pick picks[ND];
    int np = 0, nreal = 0;
    double reals[NS];
    out->stable = 1;
    for (int i = 0; i < ns; ++i) {
        double mag = hypot(wr[i], wi[i]);
        if (wr[i] > 1e-8 * lmax && mag > zero) out->stable = 0;
        if (mag <= zero) reals[nreal++] = 0.0;
        else if (wi[i] > 0.0 && np < ND) {
            eig_pick p = {wr[i], wi[i], mag, -wr[i] / mag, 0, 0};
            picks[np++] = p;
        } else if (wi[i] == 0.0) reals[nreal++] = wr[i];
    }
    /* sort the real ones by magnitude, then pair neighbours */
    for (int i = 0; i < nreal; ++i)
        for (int j = i + 1; j < nreal; ++j)
            if (fabs(reals[j]) < fabs(reals[i])) { double t = reals[i]; reals[i] = reals[j]; reals[j] = t; }
    for (int i = 0; i + 1 < nreal && np < ND; i += 2) {
        double a = reals[i], b = reals[i + 1];
        eig_pick p;
        memset(&p, 0, sizeof p);
        p.re = a;
        if (fabs(a) <= zero && fabs(b) <= zero) p.rigid = 1;
        else {
            p.wn = sqrt(fabs(a * b));
            p.zeta = p.wn > 0.0 ? -(a + b) / (2.0 * p.wn) : (double)NAN;
            p.over = 1;
            if (fabs(a) <= zero) { p.wn = fabs(b); p.re = b; p.zeta = (double)INFINITY; }
        }
        picks[np++] = p;
    }
    /* ascending natural frequency */
    for (int i = 0; i < np; ++i)
        for (int j = i + 1; j < np; ++j)
            if (picks[j].wn < picks[i].wn) { eig_pick t = picks[i]; picks[i] = picks[j]; picks[j] = t; }
    out->n_modes = np;
    /* eigenvectors; a repeated eigenvalue (the x and y modes of a symmetric robot) has a subspace, in
     * which the vectors nearest to single coordinates are chosen one after the other. The stiffness comes
     * from central differences, so a pair that is repeated in exact arithmetic arrives split by ~1e-6 of
     * its frequency; any non-reciprocal part of K then turns the pair into two whirls (x + i y, x - i y)
     * whose real parts are the same vector. Pairs closer than 1e-5 in frequency and 1e-4 in damping ratio
     * are therefore one subspace; pairs split further (a whirl with its own damping) keep their own. */
    double complex vec[ND][NS];
    int have[ND];
    for (int k = 0; k < np;) {
        int d = 1;
        while (k + d < np && fabs(picks[k + d].wn - picks[k].wn) <= fmax(1e-7 * lmax, 1e-5 * picks[k].wn) &&
               fabs(picks[k + d].zeta - picks[k].zeta) <= 1e-4 * (1.0 + fabs(picks[k].zeta)))
            ++d;
        double complex basis[ND][NS];
        int nb = 0;
        for (int j = 0; j < d; ++j) {
            double st[NS], xr[NS], xi[NS];
            for (int i = 0; i < ns; ++i) st[i] = cos(1.0 + 2.3 * i + 1.7 * j * (i + 1)); /* distinct starts */
            if (cda_eigenvector(ns, A, picks[k + j].re, picks[k + j].im, d > 1 ? st : NULL, xr, xi) != 0) continue;
            double complex v[NS];
            for (int i = 0; i < ns; ++i) v[i] = CMPLX(xr[i], xi[i]);
            for (int b = 0; b < nb; ++b) { /* Gram-Schmidt against the basis so far */
                double complex dot = 0.0;
                for (int i = 0; i < ns; ++i) dot += conj(basis[b][i]) * v[i];
                for (int i = 0; i < ns; ++i) v[i] -= dot * basis[b][i];
            }
            double nv = 0.0;
            for (int i = 0; i < ns; ++i) nv += creal(v[i] * conj(v[i]));
            nv = sqrt(nv);
            if (!(nv > 1e-6)) continue;
            for (int i = 0; i < ns; ++i) basis[nb][i] = v[i] / nv;
            ++nb;
        }
        for (int j = 0; j < d; ++j) {
            have[k + j] = nb > 0;
            if (nb == 0) continue;
            /* the coordinate best represented in the remaining subspace, and its projection there */
            int best_c = 0;
            double best_w = -1.0;
            for (int c = 0; c < n; ++c) {
                double wgt = 0.0;
                for (int b = 0; b < nb; ++b) wgt += creal(basis[b][c] * conj(basis[b][c]));
                if (wgt > best_w) { best_w = wgt; best_c = c; }
            }
            double complex v[NS];
            for (int i = 0; i < ns; ++i) v[i] = 0.0;
            for (int b = 0; b < nb; ++b)
                for (int i = 0; i < ns; ++i) v[i] += conj(basis[b][best_c]) * basis[b][i];
            for (int i = 0; i < ns; ++i) vec[k + j][i] = v[i];
            /* remove it from the subspace */
            double nv = 0.0;
            for (int i = 0; i < ns; ++i) nv += creal(v[i] * conj(v[i]));
            nv = sqrt(nv);
            double complex u[NS];
            for (int i = 0; i < ns; ++i) u[i] = v[i] / (nv > 0.0 ? nv : 1.0);
            for (int b = 0; b < nb; ++b) {
                double complex dot = 0.0;
                for (int i = 0; i < ns; ++i) dot += conj(u[i]) * basis[b][i];
                for (int i = 0; i < ns; ++i) basis[b][i] -= dot * u[i];
            }
            /* re-orthonormalise what is left */
            int nb2 = 0;
            for (int b = 0; b < nb; ++b) {
                for (int c = 0; c < nb2; ++c) {
                    double complex dot = 0.0;
                    for (int i = 0; i < ns; ++i) dot += conj(basis[c][i]) * basis[b][i];
                    for (int i = 0; i < ns; ++i) basis[b][i] -= dot * basis[c][i];
                }
                double nn = 0.0;
                for (int i = 0; i < ns; ++i) nn += creal(basis[b][i] * conj(basis[b][i]));
                nn = sqrt(nn);
                if (nn > 1e-6) {
                    for (int i = 0; i < ns; ++i) basis[nb2][i] = basis[b][i] / nn;
                    ++nb2;
                }
            }
            nb = nb2;
        }
        k += d;
    }
    for (int k = 0; k < np; ++k) shape_of(m, out, vec[k], have[k], picks[k], &out->modes[k]);
    return np == n ? CDPR_OK : CDPR_ERR_SOLVER;
}

int cdpr_linearisation_mode_of(const cdpr_linearisation *lin, int k)
{
    int best = -1;
    double e = 0.0;
    for (int i = 0; i < lin->n_modes; ++i)
        if (lin->modes[i].energy[k] > e) {
            e = lin->modes[i].energy[k];
            best = i;
        }
    return best;
}
