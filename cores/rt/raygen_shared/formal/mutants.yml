# Mutants of this core's RTL that `sw/dev mutate fxray:rt:raygen_shared` runs and the formal target cannot
# kill because they do not change the design's behaviour: mutant id (see `sw/dev mutate raygen_shared --list`)
# and the reason.
equivalent:
  md71c0f21: >-
    rt_rr_arb.sv, the gnt_idx loop starting at i = 1: the step it skips ORs PW'(0) into gnt_idx, which adds no bit
  m31eb3461: >-
    rt_rr_arb.sv, the req_hi loop to i <= N: the extra step writes req_hi[N], outside the vector, which changes
    nothing (a write out of range is ignored)
  mbbded21d: >-
    the res_valid loop to p <= NPIPE: the extra step writes res_valid[NPIPE], outside the vector (ignored)
  m0d0ba583: >-
    `unused` (rg_gnt's lint sink) stuck at 0: the signal drives nothing
  m93e219c1: >-
    `unused` (rg_gnt's lint sink) stuck at 1: the signal drives nothing
  mc1fe22b5: >-
    rt_rr_arb.sv, the gnt_idx loop to i <= N: the extra step ORs PW'(N) into gnt_idx, which is 0 for a power-of-two
    N (NPIPE = 4 in the proof and the core); for another N it would OR an out-of-range read, so keep the bound
  ma38bb19f: >-
    rt_rr_arb.sv, ptr reset to '1: the round robin then starts at the last requester instead of the first; the
    contract (one grant, only to a requester, each held request within NPIPE cycles) does not fix the start
