/*
 * The mean of K linear systems with the same inputs and outputs, realised as one system: the
 * parallel bank (docs/theory.md §18.3). With G_k(s) = C_k (sI - A_k)^-1 (B_k + s Bp_k) + D_k + s Dp_k,
 *     A = blkdiag(A_k),  B = [B_1; ...; B_K],  Bp = [Bp_1; ...; Bp_K],
 *     C = [C_1 ... C_K] / K,  D = sum D_k / K,  Dp = sum Dp_k / K
 * has G(s) = sum G_k(s) / K exactly, at every frequency and in the time domain.
 */
#ifndef RT_LTI_BANK_H
#define RT_LTI_BANK_H

#include "lti.h"

/** out = the mean of the K systems s[0..K-1] (equal nu and ny; ROTYRE_E_ARG otherwise). */
int rt_lti_bank_mean(const rt_lti *const *s, int K, rt_lti *out, rt_err *e);

/**
 * System k of a bank of K equal-sized systems made by rt_lti_bank_mean: A's, B's and Bp's
 * block k, C's block k times K, the bank's (mean) D and Dp; so that the mean of the K
 * systems' G is the bank's. ROTYRE_E_ARG when s is not such a bank (nx not a multiple of K, an
 * entry of A outside the diagonal blocks).
 */
int rt_lti_bank_member(const rt_lti *s, int K, int k, rt_lti *out, rt_err *e);

#endif
