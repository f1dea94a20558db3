/*
 * VARINF: the output channels of one call, in the TYDEX/Adams layout (abg_varptr), 1-based
 * channel numbers as in rotyre_sti.h and docs/sti.md.
 *
 * W axes (TYDEX): origin at the contact point (here the normal-force centroid of the
 * contact), z along the road normal there, x = wheel plane ∩ road plane forward
 * (y_C × n normalised), y = z × x. The W-frame forces are the forces on the wheel (FORCES)
 * moved to the contact point; without contact they are 0. Slips are kinematic (the shell
 * model has no relaxation states): velocities are those of the carrier point at the contact
 * relative to the ground body, rolling speed Re * (rim spin + carrier spin about y).
 */
#include <math.h>
#include <string.h>

#include "sti_internal.h"

#define STI_VX_LOW 0.1 /* m/s: floor of |Vx| in the slip denominators */

static double dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void cross3(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

static void set3(double *v, int channel, const double a[3])
{
    for (int i = 0; i < 3; ++i) v[channel - 1 + i] = a[i];
}

void sti_varinf(const sti_instance *inst, const rotyre_wheel_state *k, const rotyre_wheel_output *out, double *v)
{
    memset(v, 0, ROTYRE_STI_NVARS * sizeof *v);
    static const double I3[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    const double *Rg = inst->ground_set ? inst->ground.R : I3;
    const double zero[3] = {0, 0, 0};
    const double *gpos = inst->ground_set ? inst->ground.pos : zero;
    const double *gvel = inst->ground_set ? inst->ground.vel : zero;
    const double *gom = inst->ground_set ? inst->ground.omega : zero;
    const double *yC = k->R + 3, *c = k->c;

    const int contact = out->contact_elements > 0 && isfinite(out->contact_point[0]) &&
                        isfinite(out->road_normal[0]) && isfinite(out->loaded_radius);
    double n[3], P[3];
    for (int i = 0; i < 3; ++i) {
        n[i] = contact ? out->road_normal[i] : Rg[6 + i];
        P[i] = contact ? out->contact_point[i] : c[i];
    }
    double xW[3], yW[3];
    cross3(yC, n, xW);
    double lx = sqrt(dot3(xW, xW));
    if (lx < 1e-9) { /* spin axis along the normal: no wheel plane direction, take the carrier x */
        memcpy(xW, k->R, sizeof xW);
        lx = 1.0;
    }
    for (int i = 0; i < 3; ++i) xW[i] /= lx;
    cross3(n, xW, yW);

    /* forces and moments at the contact point, W and SAE axes */
    if (contact) {
        double r[3], rxF[3], M[3];
        for (int i = 0; i < 3; ++i) r[i] = c[i] - P[i];
        cross3(r, out->Fw, rxF);
        for (int i = 0; i < 3; ++i) M[i] = out->Mw[i] + rxF[i];
        const double W[6] = {dot3(out->Fw, xW), dot3(out->Fw, yW), dot3(out->Fw, n),
                             dot3(M, xW),       dot3(M, yW),       dot3(M, n)};
        for (int i = 0; i < 6; ++i) {
            v[ROTYRE_STI_VAR_FX_W - 1 + i] = W[i];
            v[ROTYRE_STI_VAR_FX_ISO - 1 + i] = W[i];
            v[ROTYRE_STI_VAR_FX_SAE - 1 + i] = (i == 0 || i == 3) ? W[i] : -W[i];
        }
        if (W[2] > 0) {
            v[55 - 1] = fabs(W[0]) / W[2]; /* friction used, longitudinal */
            v[56 - 1] = fabs(W[1]) / W[2]; /* and lateral */
        }
    }
    set3(v, ROTYRE_STI_VAR_FX_HUB, out->F);
    set3(v, ROTYRE_STI_VAR_FX_HUB + 3, out->M);

    /* camber: the spin axis' tilt out of the road plane */
    const double s = dot3(yC, n);
    v[ROTYRE_STI_VAR_CAMBER - 1] = asin(s > 1 ? 1 : s < -1 ? -1 : s);

    /* kinematics at the contact point relative to the ground body */
    double rP[3], wxr[3], gr[3], gwxr[3], vP[3];
    for (int i = 0; i < 3; ++i) rP[i] = P[i] - c[i];
    cross3(k->w, rP, wxr);
    for (int i = 0; i < 3; ++i) gr[i] = P[i] - gpos[i];
    cross3(gom, gr, gwxr);
    for (int i = 0; i < 3; ++i) vP[i] = k->v[i] + wxr[i] - gvel[i] - gwxr[i];
    double vc[3]; /* the wheel centre, for the closing velocity */
    for (int i = 0; i < 3; ++i) gr[i] = c[i] - gpos[i];
    cross3(gom, gr, gwxr);
    for (int i = 0; i < 3; ++i) vc[i] = k->v[i] - gvel[i] - gwxr[i];

    const double R0 = inst->unloaded_radius;
    const double deflection = contact ? fmax(0.0, R0 - out->loaded_radius) : 0.0;
    const double Re = R0 - deflection / 3.0; /* estimate for radial tyres */
    const double spin_abs = out->spin + dot3(k->w, yC);
    const double Vx = dot3(vP, xW), Vy = dot3(vP, yW);
    const double Vsx = Vx - Re * spin_abs, Vsy = Vy;
    const double den = fmax(fabs(Vx), STI_VX_LOW);
    const double alpha = atan(-Vsy / den), kappa = -Vsx / den;
    v[ROTYRE_STI_VAR_SLIP_ANGLE - 1] = alpha;
    v[ROTYRE_STI_VAR_LONG_SLIP - 1] = kappa;
    v[51 - 1] = alpha; /* "without relaxation": the same, the model has no relaxed slips */
    v[52 - 1] = kappa;
    v[ROTYRE_STI_VAR_DEFLECTION - 1] = deflection;
    v[ROTYRE_STI_VAR_CLOSING_VEL - 1] = -dot3(vc, n);
    v[ROTYRE_STI_VAR_VSX - 1] = Vsx;
    v[ROTYRE_STI_VAR_VSY - 1] = Vsy;
    v[ROTYRE_STI_VAR_VX - 1] = dot3(vc, xW);
    v[ROTYRE_STI_VAR_RE - 1] = Re;
    v[ROTYRE_STI_VAR_SPIN - 1] = out->spin;
    if (contact) {
        set3(v, ROTYRE_STI_VAR_CP, P);
        v[ROTYRE_STI_VAR_LOADED_RADIUS - 1] = out->loaded_radius;
        /* friction scale of the road under the contact point (road frame) */
        double pr[3];
        const double d[3] = {P[0] - gpos[0], P[1] - gpos[1], P[2] - gpos[2]};
        for (int j = 0; j < 3; ++j) pr[j] = dot3(Rg + 3 * j, d); /* R^T d */
        double mu = NAN;
        if (rotyre_road_eval(inst->road, pr[0], pr[1], NULL, NULL, &mu) >= 0 && isfinite(mu)) {
            v[ROTYRE_STI_VAR_MU - 1] = mu;
            v[ROTYRE_STI_VAR_MU] = mu;
        }
    }
    set3(v, ROTYRE_STI_VAR_NORMAL, n);
}
