# Mutants of this core's RTL that `sw/dev mutate fxray:rt:sched` runs and the formal target cannot kill because
# they do not change the design's behaviour: mutant id (see `sw/dev mutate sched --list`) and the reason.
equivalent:
  m2d7d6950: >-
    pix without its `busy &&` term: outside a batch x == w_b (both 0 after rst; a batch ends only with
    x_next == w_b), so `x < w_b` is already false there
  m5eaffd63: >-
    the width clamp with >= instead of >: at width == MAX_W both give MAX_W
