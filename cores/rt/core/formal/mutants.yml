# Mutants of this core's RTL that `sw/dev mutate fxray:rt:core` runs and the formal target cannot kill because
# they do not change the design's behaviour: mutant id (see `sw/dev mutate core --list`) and the reason.
equivalent:
  m8a6fb966: >-
    the ret_i loop starting at i = 1: the step it skips ORs PW'(0) into ret_i, which adds no bit
