# Mutants of this core's RTL that `sw/dev mutate fxray:bus:avm_burst_writer` runs and the formal target cannot
# kill because they do not change the design's behaviour: mutant id (see `sw/dev mutate avm_burst_writer --list`)
# and the reason.
equivalent:
  mce654cc1: >-
    s_ready without its `!in_row ||` term: outside a row ended is low and the FIFO is empty (cnt = 0 != MAX_BURST),
    so the rest of the expression is already 1 there
  mee6b7e84: >-
    row_done without its `in_row &&` term: ended is low outside a row (set only by a word accepted in a row,
    cleared with row_done and by rst), so the rest of the expression is already 0 there
  mc11d384d: >-
    cur_row and waddr sampled in every idle cycle instead of only at the row's first word: they are read only in
    a row, and the last idle sample is the one taken at the accepting cycle, as before
