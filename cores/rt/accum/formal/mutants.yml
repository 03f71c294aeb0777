# Mutants of this core's RTL that `sw/dev mutate fxray:rt:accum` runs and the formal target cannot kill because
# they do not change the design's behaviour: mutant id (see `sw/dev mutate accum --list`) and the reason.
equivalent:
  m4d8b4089: >-
    rt_accum_ram.sv, the RAM word declared one bit wider ([W-0:0]): the extra top bit is written with the
    zero-extended data, so it is always 0, and q takes only the low W bits
