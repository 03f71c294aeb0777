// SPDX-License-Identifier: Apache-2.0
// rt_accum: the colour line buffer. Each ray's Q8.4 contribution is added, with saturation, to its pixel of the
// row being rendered (read-modify-write in block RAM, one contribution per cycle at full rate); two buffers,
// so one row accumulates while the previous one is read out as a stream of 64-bit words of 2 pixels
// (0x00RRGGBB each, 8-bit channels rounded half up and saturated: fxray.fixed.light.accumulate and flush).
//
// Organisation: 2 buffers x 2 banks (even / odd pixels) of rt_accum_ram, DEPTH = ceil(MAX_W/2) words of
// 3*ACC_W bits; pixel x lives in bank x[0] at address x >> 1, so one read of both banks gives a word.
// A buffer is FREE (cleared), ACC (accumulating the open row), FULL (closed, waiting for the read-out) or
// READ (being read out and cleared behind the read). Rows are read out in the order they were closed.
//
// Timing and handshakes:
//   - Reset: the cycle after rst starts a clearing sweep of all four banks, one address per cycle; open_ready
//     stays low for DEPTH cycles after the reset cycle (240 at MAX_W = 480) and then rises.
//   - open (with open_row, and width sampled) is accepted in a cycle where open_ready is high; the row is open
//     from the next cycle on. width is latched per row (clamped to MAX_W), so it may change between rows.
//   - add_*: at most one contribution per cycle, to the open row, accepted from the cycle after the open up to
//     and including the close cycle. The add reads the pixel (cycle 0), adds and writes it back (cycle 1); a
//     contribution to the same pixel in the next cycle takes the sum being written (forwarding), so
//     back-to-back adds to one pixel are exact.
//   - close ends the open row; its read-out starts when no other row is being read out (and its last write has
//     landed): the first word is valid 3 cycles after the close at the earliest, then one word per cycle while
//     out_ready is high. A row of width w takes at most ceil(w/2) + 3 cycles with out_ready high from the
//     cycle after it is closed (or after the previous row's last word is accepted) to its last word's
//     acceptance (proved). out_data/out_last/out_row are held while out_valid && !out_ready.
//   - The buffer is free again (open_ready) the cycle after the row's last word is accepted.
// Bad input (never X, never a hang; each sets the sticky err, cleared only by rst):
//   - add_valid with no row open (including the open cycle itself), or add_px >= the row's width: dropped;
//   - open while open_ready is low (clearing after reset, a row already open, or both buffers busy): ignored;
//   - open with width == 0: ignored (no row is opened, so the next add/close also flags);
//   - open with width > MAX_W: the row opens with width MAX_W (pixels >= MAX_W are then dropped as above);
//   - close with no row open: ignored.
// out_data is 0 while out_valid is low; an odd width pads the last word's upper pixel with 0.
`default_nettype none

module rt_accum #(
  parameter int MAX_W = 480,                        // longest row (pixels); the buffer depth
  parameter int PX_W  = rt_pkg::PX_W,               // pixel column / row index width
  parameter int ACC_W = rt_pkg::ACC_W,              // per-channel accumulator, Q8.(ACC_W-8)
  localparam int DEPTH = (MAX_W + 1) / 2,           // DO NOT OVERRIDE: words (pixel pairs) per bank
  localparam int AW    = DEPTH > 1 ? $clog2(DEPTH) : 1,  // DO NOT OVERRIDE: bank address width
  localparam int NW    = $clog2(DEPTH + 1),         // DO NOT OVERRIDE: word count width
  localparam int WW    = $clog2(MAX_W + 1),         // DO NOT OVERRIDE: latched row width
  localparam int DW    = 3 * ACC_W                  // DO NOT OVERRIDE: RAM word {r, g, b}
) (
  input  wire              clk,
  input  wire              rst,                     // synchronous, active high: drops every row, then clears
  input  wire [PX_W-1:0]   width,                   // row width in pixels, sampled at each accepted open
  // row control
  output logic             open_ready,              // a cleared buffer is free and no row is open
  input  wire              open,                    // open row open_row (accepted when open_ready)
  input  wire [PX_W-1:0]   open_row,
  input  wire              close,                   // the open row is complete: queue it for read-out
  // contributions to the open row, at most one per cycle
  input  wire              add_valid,
  input  wire [PX_W-1:0]   add_px,                  // pixel column
  input  wire [ACC_W-1:0]  add_r,                   // Q8.4 contribution per channel (saturating add)
  input  wire [ACC_W-1:0]  add_g,
  input  wire [ACC_W-1:0]  add_b,
  // read-out stream (valid/ready; data held while valid && !ready)
  output logic             out_valid,
  input  wire              out_ready,
  output logic [63:0]      out_data,                // pixel 2i in [31:0], 2i+1 in [63:32], each 0x00RRGGBB
  output logic             out_last,                // last word of the row
  output logic [PX_W-1:0]  out_row,                 // the row being read out
  output logic             err                      // sticky: a bad input was seen (see above)
`ifdef FORMAL
  ,
  input  wire [3*ACC_W-1:0] f_rdw                   // proof only: what a RAM returns for a read-during-write
`endif
);

  localparam int FRAC = ACC_W - 8;                  // fraction bits of the accumulator (4 at ACC_W = 12)

  if (MAX_W < 1 || MAX_W >= (1 << PX_W)) begin : g_bad_max_w
    $error("rt_accum: MAX_W must be in 1..2^PX_W - 1");
  end
  if (ACC_W < 9) begin : g_bad_acc_w
    $error("rt_accum: ACC_W must be >= 9 (8 integer bits and at least one fraction bit)");
  end

  typedef enum logic [1:0] {FREE, ACC, FULL, READ} st_t;

  // ---------------------------------------------------------------- per-buffer state
  st_t             st  [2];
  logic [PX_W-1:0] row [2];
  logic [WW-1:0]   w   [2];                         // latched, clamped row width (>= 1 unless FREE)

  logic acc_on, acc_b;                              // a row is open, in buffer acc_b
  logic full_on, full_b;                            // a closed row waits, in buffer full_b (at most one)
  logic free_b;                                     // a FREE buffer (when open_ready)
  logic rd_b, rd_on;                                // the buffer being read out
  always_comb begin
    acc_on  = st[0] == ACC || st[1] == ACC;
    acc_b   = st[1] == ACC;
    full_on = st[0] == FULL || st[1] == FULL;
    full_b  = st[1] == FULL;
    free_b  = st[0] != FREE;
    rd_on   = st[rd_b] == READ;
  end

  // ---------------------------------------------------------------- reset clearing sweep
  logic          clr_on;
  logic [AW-1:0] clr_a;
  always_ff @(posedge clk)
    if (rst) begin
      clr_on <= 1'b1;
      clr_a  <= '0;
    end else if (clr_on) begin
      clr_a <= clr_a + 1'b1;
      if (clr_a == AW'(DEPTH - 1)) clr_on <= 1'b0;
    end

  // ---------------------------------------------------------------- row control and input checks
  logic          open_ok, close_ok, add_ok, bad;
  logic [WW-1:0] w_open;
  // open_ready is registered state only (its own assign, so a parent may gate open with it without a loop)
  assign open_ready = !clr_on && !acc_on && (st[0] == FREE || st[1] == FREE);
  always_comb begin
    open_ok    = open && open_ready && width != '0;
    w_open     = width > PX_W'(MAX_W) ? WW'(MAX_W) : WW'(width);
    close_ok   = close && acc_on;
    add_ok     = add_valid && acc_on && add_px < PX_W'(w[acc_b]);
    bad        = (add_valid && !add_ok) || (open && !open_ok) || (open_ok && width > PX_W'(MAX_W))
              || (close && !acc_on);
  end

  // ---------------------------------------------------------------- accumulate: read (cycle 0), add + write (1)
  logic            s1_v, s1_b, s1_k;                // the contribution whose pixel was read last cycle
  logic [AW-1:0]   s1_a;
  logic [DW-1:0]   s1_d;
  logic            wr_v, wr_b, wr_k;                // the write that landed at the last edge
  logic [AW-1:0]   wr_a;
  logic [DW-1:0]   wr_d;
  logic [DW-1:0]   q [2][2];                        // RAM read data [buffer][bank]
  logic            fwd;
  logic [DW-1:0]   base, sum;

  always_ff @(posedge clk) begin
    s1_v <= !rst && add_ok;
    s1_b <= acc_b;
    s1_k <= add_px[0];
    s1_a <= AW'(add_px >> 1);
    s1_d <= {add_r, add_g, add_b};
    wr_v <= !rst && s1_v;
    wr_b <= s1_b;
    wr_k <= s1_k;
    wr_a <= s1_a;
    wr_d <= sum;
  end

  // The read of s1's pixel happened at the edge where wr's write landed: if that was the same pixel, the RAM
  // returned the value before it, so take the value written instead.
  always_comb begin
    fwd = wr_v && wr_b == s1_b && wr_k == s1_k && wr_a == s1_a;
`ifdef RT_ACCUM_BUG
    base = q[s1_b][s1_k];                           // planted bug: no forwarding (a back-to-back add is lost)
`else
    base = fwd ? wr_d : q[s1_b][s1_k];
`endif
    for (int c = 0; c < 3; c++) begin
      logic [ACC_W:0] s;
      s = {1'b0, base[c*ACC_W +: ACC_W]} + {1'b0, s1_d[c*ACC_W +: ACC_W]};
      sum[c*ACC_W +: ACC_W] = s[ACC_W] ? '1 : s[ACC_W-1:0];  // ACC_MAX = 2^ACC_W - 1
    end
  end

  // ---------------------------------------------------------------- read-out: read both banks, clear behind
  logic [NW-1:0] rd_a;                              // next word to read
  logic [AW-1:0] o_a;                               // the word on the output (in the RAMs' q registers)
  logic          rclr;                              // clear word o_a of buffer rd_b (read at the last edge)
  logic [NW-1:0] rd_n;                              // words in the row being read out
  logic          start, iss, last_w, fin;
  always_comb begin
    rd_n   = NW'(((WW + 1)'(w[rd_b]) + 1'b1) >> 1);   // ceil(w / 2), without overflow at w = 2^WW - 1
    start  = !rd_on && full_on && !(s1_v && s1_b == full_b);  // its last contribution has been written
    iss    = rd_on && rd_a != rd_n && (!out_valid || out_ready);
    last_w = rd_a == rd_n;         // used only with out_valid, where rd_a = o_a + 1: o_a is the row's last word
    fin    = out_valid && out_ready && last_w;
  end

  always_ff @(posedge clk)
    if (rst) begin
      out_valid <= 1'b0;
      rclr      <= 1'b0;
    end else begin
      if (iss) out_valid <= 1'b1;
      else if (out_ready) out_valid <= 1'b0;
      rclr <= iss;
    end

  always_ff @(posedge clk) begin
    if (start) rd_a <= '0;
    else if (iss) rd_a <= rd_a + 1'b1;
    if (iss) o_a <= AW'(rd_a);
  end

  // ---------------------------------------------------------------- buffer state
  always_ff @(posedge clk)
    if (rst) begin
      st   <= '{FREE, FREE};
      row  <= '{'0, '0};
      w    <= '{'0, '0};
      rd_b <= 1'b0;
      err  <= 1'b0;
    end else begin
      for (int b = 0; b < 2; b++) begin
        if (open_ok && free_b == 1'(b)) begin
          st[b]  <= ACC;
          row[b] <= open_row;
          w[b]   <= w_open;
        end
        if (close_ok && acc_b == 1'(b)) st[b] <= FULL;
        if (start && full_b == 1'(b)) st[b] <= READ;
        if (fin && rd_b == 1'(b)) st[b] <= FREE;
      end
      if (start) rd_b <= full_b;
      err <= err || bad;
    end

  // ---------------------------------------------------------------- the four banks and their port muxes
`ifdef FORMAL
  // The proof's symbolic pixel f_x (an arbitrary constant: a register that never changes) and its RAM words.
  logic [PX_W-1:0] f_x;
  always_ff @(posedge clk) f_x <= f_x;
  logic [AW-1:0] f_xa;
  logic          f_xk;
  assign f_xa = AW'(f_x >> 1);
  assign f_xk = f_x[0];
  logic [DW-1:0] f_mem [2][2];                      // mem[f_xa] of each bank
`endif
  for (genvar b = 0; b < 2; b++) begin : g_buf
    for (genvar k = 0; k < 2; k++) begin : g_bank
      logic          we, re, clr_here;
      logic [AW-1:0] wa, ra;
      logic [DW-1:0] wd;
      always_comb begin
        // writes: the reset sweep, the read-out's clear, or the accumulator's write-back (never two at once)
        clr_here = clr_on || (rclr && rd_b == 1'(b));
        we = clr_here || (s1_v && s1_b == 1'(b) && s1_k == 1'(k));
        wa = clr_on ? clr_a : rclr && rd_b == 1'(b) ? o_a : s1_a;
        wd = clr_here ? '0 : sum;
        // reads: the read-out (both banks of rd_b) or the accumulator's read (never the same buffer)
        re = (iss && rd_b == 1'(b)) || (add_ok && acc_b == 1'(b) && add_px[0] == 1'(k));
        ra = iss && rd_b == 1'(b) ? AW'(rd_a) : AW'(add_px >> 1);
      end
      rt_accum_ram #(.DEPTH(DEPTH), .W(DW)) u_ram (
        .clk, .we, .wa, .wd, .re, .ra, .q(q[b][k])
`ifdef FORMAL
        , .f_a(f_xa), .f_d(f_mem[b][k]), .f_rdw
`endif
      );
    end
  end

  // ---------------------------------------------------------------- output
  // round half up, saturate at 255: (a + 2^(FRAC-1)) >> FRAC is the integer part a[ACC_W-1:FRAC] (8 bits) plus
  // the rounding bit a[FRAC-1], an 8-bit increment that overflows only from 255 (then 255 again)
  function automatic logic [7:0] flush8(logic [ACC_W-1:0] a);
    return &a[ACC_W-1:FRAC] ? 8'hff : a[ACC_W-1:FRAC] + 8'(a[FRAC-1]);
  endfunction

  function automatic logic [31:0] pixel(logic [DW-1:0] d);
    return {8'h00, flush8(d[2*ACC_W +: ACC_W]), flush8(d[ACC_W +: ACC_W]), flush8(d[0 +: ACC_W])};
  endfunction

  always_comb begin
    out_data = '0;
    if (out_valid)
      out_data = {last_w && w[rd_b][0] ? 32'h0 : pixel(q[rd_b][1]), pixel(q[rd_b][0])};
    out_last = out_valid && last_w;
    out_row  = row[rd_b];
  end

`ifdef FORMAL
  // ================================================================ formal properties
  // The proof checks the external behaviour against a spec model kept here (the open row, the queue of closed
  // rows, the expected err) for one symbolic pixel f_x (any constant), and ties the design's state to it.

  always_comb assume (f_x < PX_W'(2 * DEPTH));

  // ---------------------------------------------------------------- the stream
  logic          f_past_valid;
  logic [NW-1:0] f_beat;
  rt_accum_out_props #(.DW(64 + PX_W), .BW(NW)) u_out (
    .clk, .rst, .valid(out_valid), .ready(out_ready), .data({out_row, out_data}), .last(out_last),
    .f_beat, .f_past_valid
  );

  // ---------------------------------------------------------------- spec model
  function automatic logic [DW-1:0] f_sat(logic [DW-1:0] a, logic [DW-1:0] d);
    logic [DW-1:0] r;
    for (int c = 0; c < 3; c++) begin
      int s;
      s = int'(a[c*ACC_W +: ACC_W]) + int'(d[c*ACC_W +: ACC_W]);
      r[c*ACC_W +: ACC_W] = s > (1 << ACC_W) - 1 ? ACC_W'((1 << ACC_W) - 1) : ACC_W'(s);
    end
    return r;
  endfunction

  function automatic logic [31:0] f_pixel(logic [DW-1:0] a);
    logic [31:0] p;
    p = '0;
    for (int c = 0; c < 3; c++) begin
      int v;
      v = (int'(a[c*ACC_W +: ACC_W]) + (1 << (FRAC - 1))) / (1 << FRAC);
      p[c*8 +: 8] = v > 255 ? 8'd255 : 8'(v);
    end
    return p;
  endfunction

  function automatic logic [NW:0] f_nw(logic [WW-1:0] wd);
    return (NW + 1)'((int'(wd) + 1) / 2);
  endfunction

  localparam int SW = $clog2(DEPTH + 1);
  logic [SW-1:0]   f_since;                         // cycles since the reset cycle, saturating at DEPTH
  logic            f_open;                          // a row is open ...
  logic [WW-1:0]   f_ow;                            // ... of this (clamped) width
  logic [PX_W-1:0] f_orow;
  logic [DW-1:0]   f_osum;                          // ... with this colour at f_x
  logic [1:0]      f_qn;                            // closed rows not yet fully read out, oldest first
  logic [WW-1:0]   f_qw   [2];
  logic [PX_W-1:0] f_qrow [2];
  logic [DW-1:0]   f_qsum [2];
  logic            f_err;
  logic [NW+1:0]   f_hold;                          // out_ready cycles since the oldest row became the head

  logic          f_ready, f_open_ok, f_add_ok, f_bad, f_pop;
  logic [DW-1:0] f_osum_next;
  always_comb begin
    f_ready     = f_since == SW'(DEPTH) && !f_open && f_qn != 2'd2;
    f_open_ok   = open && f_ready && width != '0;
    f_add_ok    = add_valid && f_open && add_px < PX_W'(f_ow);
    f_bad       = (add_valid && !f_add_ok) || (open && !f_open_ok) || (f_open_ok && width > PX_W'(MAX_W))
               || (close && !f_open);
    f_osum_next = f_add_ok && add_px == f_x ? f_sat(f_osum, {add_r, add_g, add_b}) : f_osum;
    f_pop       = out_valid && out_ready && out_last;
  end

  always_ff @(posedge clk)
    if (rst) begin
      f_since <= '0;
      f_open  <= 1'b0;
      f_qn    <= '0;
      f_err   <= 1'b0;
      f_hold  <= '0;
    end else begin
      automatic logic [1:0] n = f_qn;
      if (f_since != SW'(DEPTH)) f_since <= f_since + 1'b1;
      f_err <= f_err || f_bad;
      f_osum <= f_osum_next;
      if (f_open_ok) begin
        f_open <= 1'b1;
        f_ow   <= width > PX_W'(MAX_W) ? WW'(MAX_W) : WW'(width);
        f_orow <= open_row;
        f_osum <= '0;
      end
      if (close && f_open) f_open <= 1'b0;
      if (f_pop) begin
        f_qw[0] <= f_qw[1];
        f_qrow[0] <= f_qrow[1];
        f_qsum[0] <= f_qsum[1];
        n = n - 1'b1;
      end
      if (close && f_open) begin
        f_qw[n[0]]   <= f_ow;
        f_qrow[n[0]] <= f_orow;
        f_qsum[n[0]] <= f_osum_next;
        n = n + 1'b1;
      end
      f_qn <= n;
      if (f_qn == '0 || f_pop) f_hold <= '0;
      else if (out_ready) f_hold <= f_hold + 1'b1;
    end

  // ---------------------------------------------------------------- external behaviour
  logic [31:0] f_lane;
  logic [NW:0] f_hn;                                // words of the oldest closed row
  always_comb begin
    f_lane = f_xk ? out_data[63:32] : out_data[31:0];
    f_hn   = f_nw(f_qw[0]);
  end

  always_comb
    if (f_past_valid) begin
      a_open_ready: assert (open_ready == f_ready);
      a_err: assert (err == f_err);
      a_qn: assert (f_qn <= 2'd2);
      a_closed_only: assert (!out_valid || f_qn != '0);          // only closed rows are read out
      if (out_valid) begin
        a_out_row: assert (out_row == f_qrow[0]);                 // in the order they were closed
        a_out_last: assert (out_last == ((NW + 1)'(f_beat) == f_hn - 1'b1));
        if (f_beat == NW'(f_xa)) begin                            // every pixel: its flushed sum, or 0 padding
          a_pixel: assert (f_lane == (f_x < PX_W'(f_qw[0]) ? f_pixel(f_qsum[0]) : 32'h0));
        end
      end
      a_beats: assert (f_qn == '0 || (NW + 1)'(f_beat) < f_hn);   // each word once per row, then last
      // read-out bound: the oldest row completes within ceil(w/2) + 3 cycles with out_ready high
      a_bound: assert (f_qn == '0 || (NW + 2)'(f_hold) < (NW + 2)'(f_hn) + 3);
      a_no_out_data: assert (out_valid || out_data == '0);
    end

  // ---------------------------------------------------------------- ties of the design's state to the model
  logic          f_hb;                              // buffer of the oldest closed row
  logic [NW+2:0] f_pot;                             // out_ready cycles it still needs at most
  logic [DW-1:0] f_eff [2];                         // value of f_x in each buffer once s1 is written back
  logic          f_s1x, f_wrx;
  always_comb begin
    f_hb  = rd_on ? rd_b : full_b;
    f_s1x = s1_v && s1_k == f_xk && s1_a == f_xa;
    f_wrx = wr_v && wr_k == f_xk && wr_a == f_xa;
    for (int b = 0; b < 2; b++)
      f_eff[b] = f_s1x && s1_b == 1'(b) ? f_sat(f_mem[b][f_xk], s1_d) : f_mem[b][f_xk];
    if (!rd_on) f_pot = (NW + 3)'(f_hn) + (s1_v && s1_b == full_b ? (NW + 3)'(3) : (NW + 3)'(2));
    else if (!out_valid) f_pot = (NW + 3)'(f_hn) - (NW + 3)'(f_beat) + 1'b1;
    else f_pot = (NW + 3)'(f_hn) - (NW + 3)'(f_beat);
  end

  always_comb
    if (f_past_valid) begin
      // reset sweep
      a_sweep: assert (clr_on == (f_since != SW'(DEPTH)));
      if (clr_on) begin
        assert (clr_a == AW'(f_since));
        assert (st[0] == FREE && st[1] == FREE && !s1_v && !wr_v && !rclr);
      end
      // buffer roles against the model
      assert (!(st[0] == ACC && st[1] == ACC) && !(st[0] == FULL && st[1] == FULL));
      assert (!(st[0] == READ && st[1] == READ) && st[!rd_b] != READ);
      assert (f_open == acc_on);
      if (acc_on) assert (w[acc_b] == f_ow && row[acc_b] == f_orow && f_eff[acc_b] == f_osum);
      if (f_open) assert (f_ow != '0 && f_ow <= WW'(MAX_W) && (f_x < PX_W'(f_ow) || f_osum == '0));
      assert (f_qn == 2'(st[0] == FULL || st[0] == READ) + 2'(st[1] == FULL || st[1] == READ));
      if (f_qn != '0) begin
        assert (w[f_hb] == f_qw[0] && row[f_hb] == f_qrow[0]);
        assert (f_qw[0] != '0 && f_qw[0] <= WW'(MAX_W) && (f_x < PX_W'(f_qw[0]) || f_qsum[0] == '0));
        if (st[f_hb] == FULL) assert (f_eff[f_hb] == f_qsum[0] && f_beat == '0);
      end
      if (f_qn == 2'd2) begin
        assert (rd_on && st[!rd_b] == FULL);
        assert (w[!rd_b] == f_qw[1] && row[!rd_b] == f_qrow[1] && f_eff[!rd_b] == f_qsum[1]);
        assert (f_qw[1] != '0 && f_qw[1] <= WW'(MAX_W) && (f_x < PX_W'(f_qw[1]) || f_qsum[1] == '0));
      end
      // the accumulator: only into the open row or the row just closed, within its width
      if (s1_v) begin
        assert (st[s1_b] == ACC || st[s1_b] == FULL);
        assert (32'(s1_a) * 2 + 32'(s1_k) < 32'(w[s1_b]));
      end
      if (wr_v) assert (st[wr_b] == ACC || st[wr_b] == FULL);
      if (f_wrx) assert (f_mem[wr_b][f_xk] == wr_d);                  // the write landed
      // the RAM returned the pixel as it was before the write at the same edge (wr): if that write was to
      // another pixel, the RAM data is the current value
      if (f_s1x && !(f_wrx && wr_b == s1_b)) assert (q[s1_b][f_xk] == f_mem[s1_b][f_xk]);
      if (f_s1x) begin
        a_rmw_base: assert (base == f_mem[s1_b][f_xk]);              // forwarding gives the current value
      end
      // no accumulator write into the buffer being read out
      a_no_write_read: assert (!(s1_v && rd_on && s1_b == rd_b));
      // the read-out
      if (!rd_on) assert (!out_valid && !rclr);
      if (rd_on) begin
        assert (f_qn != '0 && f_hb == rd_b);
        assert (rd_a <= NW'(f_hn) && rd_a == f_beat + NW'(out_valid));
        if (out_valid) assert (o_a == AW'(f_beat));
        if (rclr) assert (out_valid && NW'(o_a) + 1'b1 == rd_a);
        // f_x of the row being read out: not read yet, on the output, or cleared
        if (NW'(f_xa) >= rd_a || (rclr && o_a == f_xa)) assert (f_mem[rd_b][f_xk] == f_qsum[0]);
        else assert (f_mem[rd_b][f_xk] == '0);
        if (out_valid && o_a == f_xa) assert (q[rd_b][f_xk] == f_qsum[0]);
      end
      if (f_qn == '0) assert (f_beat == '0 && f_hold == '0);
      else assert ((NW + 3)'(f_hold) + f_pot <= (NW + 3)'(f_hn) + 3);
      // every FREE buffer reads as zero at f_x (after the sweep has passed it): cleared after its read-out
      a_cleared: assert ((st[0] != FREE || (clr_on && clr_a <= f_xa) || f_mem[0][f_xk] == '0)
                         && (st[1] != FREE || (clr_on && clr_a <= f_xa) || f_mem[1][f_xk] == '0));
    end

  // ---------------------------------------------------------------- covers
  logic [1:0] f_rows_out;
  always_ff @(posedge clk)
    if (rst) f_rows_out <= '0;
    else if (f_pop && f_rows_out != 2'd3) f_rows_out <= f_rows_out + 1'b1;
  always_ff @(posedge clk)
    if (f_past_valid && !$past(rst) && !rst) begin
      c_two_rows: cover (add_ok && out_valid && out_ready);          // one row accumulating, one reading
      c_queue_full: cover (f_qn == 2'd2 && out_valid && !out_ready);  // one reading (stalled), one waiting
      c_saturated: cover (out_valid && f_beat == NW'(f_xa) && f_x < PX_W'(f_qw[0])
                          && f_qsum[0][2*ACC_W +: ACC_W] == '1);      // a saturated red channel read out
      c_forward: cover (s1_v && fwd);                                 // back-to-back adds to one pixel
      c_clamped: cover (open_ok && width > PX_W'(MAX_W));
      c_err: cover (err);
      c_two_rows_out: cover (f_pop && f_rows_out == 2'd1);            // two rows read out
    end
`endif

endmodule

`default_nettype wire
