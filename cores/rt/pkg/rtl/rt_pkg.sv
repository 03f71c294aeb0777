// SPDX-License-Identifier: Apache-2.0
// rt_pkg: the constants shared by the ray-pipeline cores: number formats, object IDs, the stage period and
// the widths of the per-ray baggage. The Python model's values (sw/fxray/consts.py, fixed/*.py) are the
// specification; the pkg core's bench checks that these agree with them.
`default_nettype none

package rt_pkg;

  // ---------------------------------------------------------------- number formats (27-bit words)
  localparam int WORD    = fxp_pkg::WORD;  // every datapath word
  localparam int FRAC    = fxp_pkg::FRAC;  // P: positions, lengths, t (Q14.13)
  localparam int UFRAC   = 25;             // U: unit vectors (Q2.25; the seed's pure Q14.13 build uses 13)
  localparam int K2_FRAC = 23;             // CONE_K2 (Q4.23)

  // ---------------------------------------------------------------- the pipe
  localparam int TICKS   = 43;             // cycles per stage period (the seed's 43)

  // ---------------------------------------------------------------- object IDs (3 bits)
  localparam int ID_W       = 3;
  localparam logic [ID_W-1:0] ID_NONE    = 3'd0;  // sky, including the sun billboard
  localparam logic [ID_W-1:0] ID_SPHERE0 = 3'd1;
  localparam logic [ID_W-1:0] ID_SPHERE1 = 3'd2;
  localparam logic [ID_W-1:0] ID_CONE    = 3'd3;
  localparam logic [ID_W-1:0] ID_FLOOR   = 3'd4;

  // ---------------------------------------------------------------- per-ray baggage
  localparam int PX_W    = 11;             // pixel column / row (up to 1920 x 1440)
  localparam int DEPTH_W = 3;              // bounce 0..7
  localparam int SHIFT_W = 6;              // accumulated attenuation shift, up to 7 bounces x k = 7
  localparam int COLOR_W = 8;              // base colour per channel
  localparam int ACC_W   = 12;             // line-buffer contribution per channel, Q8.4

endpackage

`default_nettype wire
