// SPDX-License-Identifier: Apache-2.0
// rt_isect_pkg: fabric arithmetic and product schedules shared by the intersection sequences (rt_sphere_near,
// rt_cone_roots) of stages B and G. The functions are the model's fabric operations (sw/fxray/fixed/arith.py:
// sat, sabs, bitlen, shift_by, unscale) on 64-bit values with the word width as an argument; the tables give
// each product's step (ticks after the sequence's T0) and multiplier lane, so the sequences and the stages
// that check their timing read the same numbers.
`default_nettype none

package rt_isect_pkg;

  typedef logic signed [63:0] s64_t;

  // Lane shift select: which fxp_mul of a lane (rt_mul_lane) delivers the product.
  localparam logic [1:0] SH_P = 2'd0;  // FRAC (Q14.13 products)
  localparam logic [1:0] SH_A = 2'd1;  // A_FRAC = K2_FRAC = 23 (Q4.23 operands)
  localparam logic [1:0] SH_U = 2'd2;  // UFRAC (unit-vector operands)
  localparam logic [1:0] SH_S = 2'd3;  // 38 - UFRAC (the unit vector's seed v * Y, fixed.arith.unit_from)

  localparam int A_FRAC  = 23;         // the cone's a (Q4.23); = K2_FRAC
  localparam int SQ_BITS = 18;         // block scale of the sphere discriminant

  // ------------------------------------------------------------------ fabric arithmetic
  function automatic s64_t smax(int w);
    return (s64_t'(1) <<< (w - 1)) - 1;
  endfunction

  // clamp to a w-bit word; x fits when every bit from bit w-1 up equals the sign (a sign-bit check in LUTs,
  // not two 64-bit compares on carry chains)
  function automatic s64_t sat(s64_t x, int w);
    s64_t hi;
    hi = x >>> (w - 1);
    if (hi != '0 && hi != '1) return x[63] ? -smax(w) - 1 : smax(w);
    return x;
  endfunction

  function automatic s64_t sabs(s64_t x, int w);  // |x| saturated
    return sat(x < 0 ? -x : x, w);
  endfunction

  function automatic int bitlen(s64_t x);  // significant bits of x >= 0 (a priority encoder)
    int n;
    n = 0;
    for (int i = 0; i < 63; i++) if (x[i]) n = i + 1;
    return n;
  endfunction

  function automatic s64_t shift_by(s64_t x, int k, int w);  // x >> k (floor), or sat(x << -k) for k < 0
    if (k >= 0) return x >>> k;
    return sat(x <<< (-k), w);  // |x| < 2^w, -k <= 2 * SQ_BITS: no bit leaves the 64-bit word
  endfunction

  function automatic s64_t unscale(s64_t x, int k, int w);  // sat(x << k) for k >= 0, x >> -k rounded half up
    if (k >= 0) return sat(x <<< k, w);
    return (x + ((s64_t'(1) <<< (-k)) >>> 1)) >>> (-k);
  endfunction

  // ------------------------------------------------------------------ sphere near root (10 products)
  // j 0..2: oc_i d_i (U) -> b; 3..5: b d_i (U) -> perp; 6: R_s^2 (P); 7..9: perp_s,i^2 (P) -> disc.
  // Every table issues j 0 first; each product's operands come from results that arrive on its tick or earlier
  // (b one step after j 0..2, perp and k one step after j 3..5, disc one step after the last product).
  // SCHED 0 (stage B): one product per tick on one lane (the module's LANE), sphere s at steps 10 s + j;
  // SCHED 1 (stage G): packed with the cone's MODE 1 products on the three lanes (see cone_step), sphere s from
  // its step S (S1_STEP: 5, S2_STEP: 9): oc_i d_i at S, b d_i at S + 1 (both on lane i), perp_s,x^2 and
  // perp_s,y^2 at S + 2 (lanes 0, 1), perp_s,z^2 and R_s^2 at S + 3 (lanes 2, 0): two block shifters
  // (rt_sphere_near's g_par).
  localparam int S1_STEP [10] = '{5, 5, 5, 6, 6, 6, 8, 7, 7, 8};
`ifdef RT_ISECT_BUG
  // planted bug: sphere 1 one step late (its sqrt still fits), its R_s^2 and perp_s,z^2 on the lanes of the
  // cone's c d_y and w_y |a|
  localparam int S2_STEP [10] = '{10, 10, 10, 11, 11, 11, 13, 12, 12, 13};
`else
  localparam int S2_STEP [10] = '{9, 9, 9, 10, 10, 10, 12, 11, 11, 12};
`endif
  localparam int S_LANE  [10] = '{0, 1, 2, 0, 1, 2, 0, 0, 1, 2};
  // verilator lint_off UNUSEDSIGNAL
  // (j indexes a short table: its upper bits are unused by design)
  function automatic int sph_step(int sched, int s, int j);  // sphere s's product j
    return sched == 0 ? 10 * s + j : s == 0 ? S1_STEP[j] : S2_STEP[j];
  endfunction
  function automatic int sph_lane(int sched, int lane, int j);
    return sched == 0 ? lane : S_LANE[j];
  endfunction
  // verilator lint_on UNUSEDSIGNAL
  function automatic int sph_sq_step(int sched, int s);  // sphere s's sqrt start: the step after its last product
    int last;
    last = 0;
    for (int j = 0; j < 10; j++) if (sph_step(sched, s, j) > last) last = sph_step(sched, s, j);
    return last + 1;
  endfunction

  // ------------------------------------------------------------------ cone classic roots (20 / 22 products)
  // j 0..2: d_i^2 (U); 3: K2 dd_y (U) -> a; 4..6: w_i d_i (U); 7: K2 wd_y (A) -> b; 8..10: w_i^2 (P);
  // 11: K2 ww_y (A) -> c; 12: b^2 (P); 13: a c (A) -> disc, sqrt -> q; root checks: 14: c d_y (U), 15: w_y |q| (P),
  // 16: H |q| (P), 17: q d_y (U), 18: w_y |a| (A), 19: H |a| (A); shadow only: 20: ld |q| (P), 21: ld |a| (A).
  // MODE 0 (stage B): a first (lanes 0..2 at step 0, lane 2 at step 1: a valid at step 2 for the 1/a divider),
  // then lane 2 alone up to step 11 (b, then c, then b^2, a c); the checks on all lanes, root c/q at step 33
  // and root q/a at step 34 on the same lanes (N d_y lane 0, w_y |D| lane 1, H |D| lane 2: one check datapath).
  // MODE 1 (stage G): the coefficients on the three lanes, steps 0..4 (lane 2 of step 4 free); c d_y and
  // w_y |a| at step 13 (after the spheres' products); the checks that need q at steps 26 (root c/q), 27 (root q/a) (q valid from step 25).
  // Both: root c/q's last products arrive in one tick, root q/a's in the next (one check datapath checks both).
  localparam int CONE_N = 22;
  localparam int B_STEP [CONE_N] = '{0, 0, 0, 1, 3, 2, 5, 4, 7, 6, 8, 9, 10, 11, 33, 33, 33, 34, 34, 34, -1, -1};
  localparam int B_LANE [CONE_N] = '{0, 1, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2,  2,  2,  0,  1,  2,  0,  1,  2, 0, 0};
  localparam int G_STEP [CONE_N] = '{0, 0, 0, 3, 1, 1, 1, 3, 2, 2, 2, 3, 4, 4, 13, 26, 26, 27, 13, 27, 26, 27};
  localparam int G_LANE [CONE_N] = '{0, 1, 2, 0, 0, 1, 2, 1, 0, 1, 2, 2, 0, 1,  1,  0,  1,  0,  2,  1,  2,  2};

  function automatic int cone_nprod(int mode);
    return mode == 0 ? 20 : 22;
  endfunction
  // verilator lint_off UNUSEDSIGNAL
  // (j indexes a 22-entry table: its upper bits are unused by design)
  function automatic int cone_step(int mode, int j);
    return mode == 0 ? B_STEP[j] : G_STEP[j];
  endfunction
  function automatic int cone_lane(int mode, int j);
    return mode == 0 ? B_LANE[j] : G_LANE[j];
  endfunction
  // verilator lint_on UNUSEDSIGNAL

endpackage

`default_nettype wire
