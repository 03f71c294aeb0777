// SPDX-License-Identifier: Apache-2.0
// fxray simulated device: fxray_raytracer (Verilator) behind a line protocol on stdin/stdout.
//
// A persistent process that a host program (fxray.sim.device.SimDevice, libfxray's sim backend) drives as
// software drives the board: CSR accesses on the Avalon agent, kicks, waits for DONE, frame read-out from the
// frame-buffer memory. No host code runs per clock cycle: every command below runs the model to completion in
// C++ and answers with one line.
//
// Timing (the contract that keeps this harness cycle-identical to the cocotb harness, fxray.sim.harness):
//   inputs are driven just after a falling clock edge and the outputs read there; a CSR write holds write for
//   one cycle (plus every cycle of waitrequest) and returns at the falling edge after the accepting rising
//   edge; a read holds read for one cycle and returns with readdatavalid (latency 1); every access therefore
//   starts at the next falling edge. Frame cycles are counted from the rising edge that accepts the kick write
//   to the rising edge at which irq (or, polled, STATUS.DONE read back) shows the frame done.
//
// Memory model (the frame-buffer agent, fxray.sim.memory.FrameMemory does the same in cocotb): a byte array of
//   2 * FB_BYTES at MEM_BASE, 0xEE-filled; waitrequest is drawn once per cycle in which write is high (splitmix64
//   from the seed; stall iff (x >> 11) < floor(wait_p * 2^53); after max_stall stalls in a row the next draw is
//   forced to no stall; max_stall < 0: unbounded) and is 0 in every other cycle. Every cycle it checks the host
//   rules (idle after reset, command held under waitrequest, 1 <= burstcount <= MAX_BURST, 8-byte aligned
//   address, byteenable 0xFF, constant address/burstcount within a burst) and that every beat lands inside one
//   of the two frame buffers [MEM_BASE + s * FB_BYTES, + FB_BYTES). A violation is recorded (count and first
//   message) and reported by `stats` and by the `wait` that saw it; the beat outside memory is dropped.
//
// Commands (one line each; answers "ok ..." or "err <message>"):
//   reset SEED WAIT_P MAX_STALL   reset the DUT (rst for 3 cycles) and the memory model
//   w OFF VALUE [BE]              CSR write at byte offset OFF (byteenable BE, default 0xF)
//   r OFF                         CSR read           -> ok VALUE
//   kick CONTROL                  write 1 (KICK) to the CONTROL register at byte offset CONTROL and count cycles
//                                 from the edge that accepts it
//   wait IRQ BOUND POLL STATUS DMA_STATUS [EVERY]
//                                 wait for DONE: by irq (IRQ=1) or by polling STATUS every POLL cycles; then W1C
//                                 STATUS.DONE, read DMA_STATUS and W1C its ERR. BOUND: a hang is declared when
//                                 the cycles since the kick, less the memory's stall cycles, exceed BOUND, or
//                                 the cycles exceed 64 * BOUND
//                                 EVERY (optional, > 0): a line "progress CYCLES ROWS_WRITTEN ROWS" every EVERY
//                                 cycles (irq) or every poll (polled) before the answer
//                                 -> ok SLOT CYCLES BEATS DMA_ERR SPAN_LO SPAN_HI VIOLATIONS
//                                 -> err hang CYCLES <frame controller state>
//   frame SLOT W H                -> ok NBYTES UNWRITTEN, then NBYTES bytes: the (H, W, 3) RGB image
//   untouched SLOT W H            -> ok 1 if every byte of the slot after the frame's H * stride still holds 0xEE
//   run N                         run N cycles with the inputs idle
//   stats                         -> ok CYCLES BURSTS BEATS STALLS BUBBLES VIOLATIONS [first violation]
//   info                          -> ok NPIPE=.. MAX_W=.. TICKS=.. MAX_BURST=.. (the DUT's parameters)
//   state                         -> ok <frame controller state> (busy, abort, pend, slot, rows, commanded, done)
//   quit
// The harness knows no register map: the host passes every offset (from fxray.csrmap, the map's one source).
// Bad input: an unknown command or a malformed line answers err and changes nothing.
#include <cerrno>
#include <cinttypes>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "Vfxray_raytracer.h"
#include "Vfxray_raytracer___024root.h"
#include "verilated.h"

namespace {

constexpr uint64_t MEM_BASE = 0x20000000ULL;
constexpr uint64_t FB_BYTES = 1ULL << 20;
constexpr uint8_t FILL = 0xEE;
constexpr unsigned NBYTES = 8;

uint64_t splitmix64(uint64_t &s) {
  s += 0x9E3779B97F4A7C15ULL;
  uint64_t z = s;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// ------------------------------------------------------------------ the frame-buffer agent
struct Memory {
  std::vector<uint8_t> mem = std::vector<uint8_t>(2 * FB_BYTES, FILL);
  uint64_t rng = 0, thr = 0;
  long max_stall = 8, run_stall = 0;
  unsigned max_burst = 16;
  // burst state
  unsigned left = 0, beat = 0;
  uint64_t burst_addr = 0;
  unsigned burst_bc = 0;
  bool held = false, was_rst = true;
  uint64_t h_addr = 0, h_data = 0;
  unsigned h_bc = 0, h_be = 0;
  // statistics
  uint64_t cycles = 0, bursts = 0, beats = 0, stalls = 0, bubbles = 0, violations = 0;
  uint64_t span_lo = ~0ULL, span_hi = 0, frame_beats = 0;
  std::string first_violation;

  void reset(uint64_t seed, double wait_p, long mstall) {
    std::fill(mem.begin(), mem.end(), FILL);
    rng = seed;
    thr = static_cast<uint64_t>(wait_p * 9007199254740992.0);  // floor(p * 2^53), as the Python model
    max_stall = mstall;
    run_stall = 0;
    left = beat = 0;
    held = false;
    was_rst = true;
    cycles = bursts = beats = stalls = bubbles = violations = 0;
    first_violation.clear();
    new_frame();
  }
  void new_frame() { span_lo = ~0ULL; span_hi = 0; frame_beats = 0; }

  void fail(const std::string &msg) {
    if (!violations++) first_violation = "Avalon cycle " + std::to_string(cycles) + ": " + msg;
  }

  // One cycle, sampled after the falling edge: returns this cycle's waitrequest.
  bool cycle(bool rst, bool wr, uint64_t addr, unsigned bc, unsigned be, uint64_t data) {
    ++cycles;
    if (rst) { left = 0; held = false; was_rst = true; return true; }
    if (was_rst && wr) fail("write in the cycle after a reset");
    was_rst = false;
    if (held && !(wr && addr == h_addr && bc == h_bc && be == h_be && data == h_data))
      fail("command changed under waitrequest");
    if (wr) {
      if (bc < 1 || bc > max_burst) fail("burstcount " + std::to_string(bc) + " outside 1.." + std::to_string(max_burst));
      if (addr % NBYTES) fail("address not aligned to 8 bytes");
      if (be != 0xFF) fail("byteenable " + std::to_string(be) + " is not 0xFF");
      if (left && (addr != burst_addr || bc != burst_bc)) fail("address/burstcount changed inside a burst");
    } else if (left) {
      ++bubbles;
    }
    bool stall = false;
    if (wr) {
      stall = (splitmix64(rng) >> 11) < thr;
      if (max_stall >= 0 && run_stall >= max_stall) stall = false;
      run_stall = stall ? run_stall + 1 : 0;
    }
    held = wr && stall;
    if (held) { ++stalls; h_addr = addr; h_bc = bc; h_be = be; h_data = data; }
    if (wr && !stall) {
      if (!left) { burst_addr = addr; burst_bc = bc; beat = 0; left = bc; ++bursts; }
      store(burst_addr + uint64_t(beat) * NBYTES, data, be);
      ++beat; --left; ++beats; ++frame_beats;
    }
    return stall;
  }

  void store(uint64_t a, uint64_t data, unsigned be) {
    if (a < MEM_BASE || a + NBYTES > MEM_BASE + 2 * FB_BYTES) {
      fail("write outside the frame buffers");
      return;
    }
    span_lo = std::min(span_lo, a);
    span_hi = std::max(span_hi, a + NBYTES);
    uint8_t *p = &mem[a - MEM_BASE];
    for (unsigned i = 0; i < NBYTES; ++i)
      if (be >> i & 1) p[i] = uint8_t(data >> (8 * i));
  }
};

// ------------------------------------------------------------------ the device
class Device {
 public:
  Device() : ctx_(new VerilatedContext), top_(new Vfxray_raytracer(ctx_.get(), "fxray_raytracer")) {
    mem_.max_burst = unsigned(top_->rootp->fxray_raytracer__DOT__MAX_BURST);
  }
  ~Device() { top_->final(); }

  void reset(uint64_t seed, double wait_p, long max_stall) {
    mem_.reset(seed, wait_p, max_stall);
    Vfxray_raytracer &t = *top_;
    t.avs_csr_read = t.avs_csr_write = 0;
    t.avs_csr_address = 0;
    t.avs_csr_writedata = 0;
    t.avs_csr_byteenable = 0;
    t.avm_fb_waitrequest = 1;
    t.rst = 1;
    t.clk = 0;
    t.eval();
    phase_ = 0;
    for (int i = 0; i < 3; ++i) await_fall();
    t.rst = 0;
  }

  // A CSR write as fxray.sim.harness.Harness.csr_write.
  void csr_write(unsigned off, uint32_t value, unsigned be = 0xF) {
    Vfxray_raytracer &t = *top_;
    await_fall();
    t.avs_csr_address = off >> 2;
    t.avs_csr_writedata = value;
    t.avs_csr_byteenable = be;
    t.avs_csr_write = 1;
    for (;;) {
      t.eval();
      bool waiting = t.avs_csr_waitrequest;
      await_fall();
      if (!waiting) break;
    }
    t.avs_csr_write = 0;
  }

  // A CSR read as Harness.csr_read; false if readdatavalid never came (or waitrequest was seen).
  bool csr_read(unsigned off, uint32_t &value) {
    Vfxray_raytracer &t = *top_;
    await_fall();
    t.avs_csr_address = off >> 2;
    t.avs_csr_read = 1;
    t.eval();
    if (t.avs_csr_waitrequest) return false;
    await_fall();
    t.avs_csr_read = 0;
    for (int i = 0; i < 4; ++i) {
      t.eval();
      if (t.avs_csr_readdatavalid) { value = t.avs_csr_readdata; return true; }
      await_fall();
    }
    return false;
  }

  void kick(unsigned control) {
    mem_.new_frame();
    stalls_at_kick_ = mem_.stalls;
    csr_write(control, 1);
    kick_edge_ = rises_;  // csr_write returns at the falling edge after the accepting rising edge
  }

  // Harness.wait_done. Returns "" or an error line.
  std::string wait_done(bool irq, uint64_t bound, unsigned poll, unsigned st_off, unsigned dma_off,
                        uint64_t every, std::string &ok) {
    Vfxray_raytracer &t = *top_;
    uint64_t viol0 = mem_.violations;
    uint32_t status = 0, dma = 0;
    uint64_t done_edge;
    if (irq) {
      while (!t.irq) {
        if (hung(bound)) return "hang " + std::to_string(rises_ - kick_edge_) + " " + state();
        if (every && (rises_ - kick_edge_) % every == 0) report_progress();
        await_rise();
      }
      done_edge = rises_;
      if (!csr_read(st_off, status)) return "no readdatavalid for STATUS";
      if (!(status & 1)) return "irq high but STATUS has no DONE";
    } else {
      for (;;) {
        if (!csr_read(st_off, status)) return "no readdatavalid for STATUS";
        if (status & 1) break;
        if (hung(bound)) return "hang " + std::to_string(rises_ - kick_edge_) + " " + state();
        if (every) report_progress();
        for (unsigned i = 0; i < poll; ++i) await_fall();
      }
      done_edge = rises_;
    }
    csr_write(st_off, 1);
    if (t.irq && irq) await_fall();
    if (!csr_read(dma_off, dma)) return "no readdatavalid for DMA_STATUS";
    if (dma & 2) csr_write(dma_off, 2);
    char buf[256];
    uint64_t lo = mem_.frame_beats ? mem_.span_lo : 0, hi = mem_.frame_beats ? mem_.span_hi : 0;
    std::snprintf(buf, sizeof buf, "%u %" PRIu64 " %" PRIu64 " %u %" PRIu64 " %" PRIu64 " %" PRIu64,
                  (status >> 1) & 1, done_edge - kick_edge_, mem_.frame_beats, (dma >> 1) & 1, lo, hi,
                  mem_.violations - viol0);
    ok = buf;
    mem_.new_frame();  // a pending frame's bursts count from here (Harness.wait_done does the same)
    return "";
  }

  // (H, W, 3) RGB of a slot; unwritten: pixels whose pad byte is not 0.
  std::vector<uint8_t> frame(unsigned slot, unsigned w, unsigned h, uint64_t &unwritten) const {
    std::vector<uint8_t> rgb(size_t(w) * h * 3);
    uint64_t stride = uint64_t((w + 1) / 2) * 8;
    const uint8_t *base = &mem_.mem[slot * FB_BYTES];
    unwritten = 0;
    for (unsigned y = 0; y < h && (y + 1) * stride <= FB_BYTES; ++y)
      for (unsigned x = 0; x < w; ++x) {
        const uint8_t *p = base + y * stride + 4 * x;
        uint8_t *q = &rgb[(size_t(y) * w + x) * 3];
        q[0] = p[2]; q[1] = p[1]; q[2] = p[0];
        unwritten += p[3] != 0;
      }
    return rgb;
  }

  bool untouched(unsigned slot, unsigned w, unsigned h) const {
    uint64_t off = uint64_t(h) * ((w + 1) / 2) * 8;
    const uint8_t *base = &mem_.mem[slot * FB_BYTES];
    for (uint64_t i = off; i < FB_BYTES; ++i)
      if (base[i] != FILL) return false;
    return true;
  }

  void run(uint64_t n) { for (uint64_t i = 0; i < n; ++i) await_fall(); }

  std::string stats() const {
    char buf[512];
    std::snprintf(buf, sizeof buf, "%" PRIu64 " %" PRIu64 " %" PRIu64 " %" PRIu64 " %" PRIu64 " %" PRIu64 " %s",
                  rises_, mem_.bursts, mem_.beats, mem_.stalls, mem_.bubbles, mem_.violations,
                  mem_.first_violation.c_str());
    return buf;
  }

  // A progress line while a frame renders: cycles since the kick, rows written, rows of the frame.
  void report_progress() const {
    const auto *r = top_->rootp;
    std::printf("progress %" PRIu64 " %u %u\n", rises_ - kick_edge_,
                unsigned(r->fxray_raytracer__DOT__u_frame__DOT__ndone),
                unsigned(r->fxray_raytracer__DOT__u_frame__DOT__rows));
    std::fflush(stdout);
  }

  // The DUT's parameters (public_flat_rd in sim/cpp/simdev.vlt).
  std::string info() const {
    const auto *r = top_->rootp;
    char buf[160];
    std::snprintf(buf, sizeof buf, "NPIPE=%d MAX_W=%d TICKS=%d MAX_BURST=%d",
                  int(r->fxray_raytracer__DOT__NPIPE), int(r->fxray_raytracer__DOT__MAX_W),
                  int(r->fxray_raytracer__DOT__TICKS), int(r->fxray_raytracer__DOT__MAX_BURST));
    return buf;
  }

  // The frame controller's state (public_flat_rd in sim/cpp/simdev.vlt).
  std::string state() const {
    const auto *r = top_->rootp;
    char buf[256];
    std::snprintf(buf, sizeof buf, "busy=%u abort=%u pend=%u slot=%u rows=%u commanded=%u written=%u",
                  unsigned(r->fxray_raytracer__DOT__u_frame__DOT__busy),
                  unsigned(r->fxray_raytracer__DOT__u_frame__DOT__abort),
                  unsigned(r->fxray_raytracer__DOT__u_frame__DOT__pend),
                  unsigned(r->fxray_raytracer__DOT__u_frame__DOT__cur),
                  unsigned(r->fxray_raytracer__DOT__u_frame__DOT__rows),
                  unsigned(r->fxray_raytracer__DOT__u_frame__DOT__nxt),
                  unsigned(r->fxray_raytracer__DOT__u_frame__DOT__ndone));
    return buf;
  }

 private:
  // A hang: more cycles than the bound beyond the memory's stall cycles, or 64 x the bound in all (a memory
  // that stalls without end, max_stall < 0 and wait_p 1, is a hang too).
  bool hung(uint64_t bound) const {
    uint64_t t = rises_ - kick_edge_;
    return t > bound + (mem_.stalls - stalls_at_kick_) || t / 64 > bound;
  }

  // Half-cycle steps. phase_ 0: at a falling edge (inputs may be driven); 1: just after a rising edge.
  void rise() {
    Vfxray_raytracer &t = *top_;
    t.eval();
    t.avm_fb_waitrequest = mem_.cycle(t.rst, t.avm_fb_write, t.avm_fb_address, t.avm_fb_burstcount,
                                      t.avm_fb_byteenable, t.avm_fb_writedata);
    t.eval();
    t.clk = 1;
    t.eval();
    ++rises_;
    phase_ = 1;
  }
  void fall() {
    top_->clk = 0;
    top_->eval();
    phase_ = 0;
  }
  void await_fall() { if (phase_ == 0) rise(); fall(); }
  void await_rise() { if (phase_ == 1) fall(); rise(); }

  std::unique_ptr<VerilatedContext> ctx_;
  std::unique_ptr<Vfxray_raytracer> top_;
  Memory mem_;
  int phase_ = 0;
  uint64_t rises_ = 0, kick_edge_ = 0, stalls_at_kick_ = 0;
};

bool parse_u64(const char *s, uint64_t &v) {
  if (!s) return false;
  char *end;
  errno = 0;
  v = std::strtoull(s, &end, 0);
  return !errno && end != s && *end == '\0';
}

}  // namespace

int main(int argc, char **argv) {
  Verilated::commandArgs(argc, argv);
  Device dev;
  dev.reset(1, 0.3, 8);
  std::setvbuf(stdout, nullptr, _IOFBF, 1 << 20);
  char line[1024];
  while (std::fgets(line, sizeof line, stdin)) {
    char *argv_[8] = {};
    int n = 0;
    for (char *tok = std::strtok(line, " \t\r\n"); tok && n < 8; tok = std::strtok(nullptr, " \t\r\n"))
      argv_[n++] = tok;
    if (!n) continue;
    std::string cmd = argv_[0];
    uint64_t a = 0, b = 0, c = 0, d = 0, e = 0, f = 0;
    if (cmd == "quit") {
      break;
    } else if (cmd == "reset" && n == 4 && parse_u64(argv_[1], a)) {
      char *end;
      double p = std::strtod(argv_[2], &end);
      long ms = std::strtol(argv_[3], nullptr, 0);
      if (*end || !(p >= 0.0 && p <= 1.0)) { std::printf("err bad wait_p\n"); }
      else { dev.reset(a, p, ms); std::printf("ok\n"); }
    } else if (cmd == "w" && (n == 3 || n == 4) && parse_u64(argv_[1], a) && parse_u64(argv_[2], b) &&
               (n == 3 || parse_u64(argv_[3], c)) && a < 512 && a % 4 == 0 && b <= 0xFFFFFFFFULL && c <= 0xF) {
      dev.csr_write(unsigned(a), uint32_t(b), n == 4 ? unsigned(c) : 0xF);
      std::printf("ok\n");
    } else if (cmd == "r" && n == 2 && parse_u64(argv_[1], a) && a < 512 && a % 4 == 0) {
      uint32_t v;
      if (dev.csr_read(unsigned(a), v)) std::printf("ok %u\n", v);
      else std::printf("err no readdatavalid\n");
    } else if (cmd == "kick" && n == 2 && parse_u64(argv_[1], a) && a < 512 && a % 4 == 0) {
      dev.kick(unsigned(a));
      std::printf("ok\n");
    } else if (cmd == "wait" && (n == 6 || n == 7) && parse_u64(argv_[1], a) && parse_u64(argv_[2], b) &&
               parse_u64(argv_[3], c) && c > 0 && parse_u64(argv_[4], d) && parse_u64(argv_[5], e) && d < 512 &&
               e < 512 && d % 4 == 0 && e % 4 == 0 && (n == 6 || parse_u64(argv_[6], f))) {
      std::string ok, err = dev.wait_done(a != 0, b, unsigned(c), unsigned(d), unsigned(e), f, ok);
      if (err.empty()) std::printf("ok %s\n", ok.c_str());
      else std::printf("err %s\n", err.c_str());
    } else if (cmd == "frame" && n == 4 && parse_u64(argv_[1], a) && parse_u64(argv_[2], b) && parse_u64(argv_[3], c) &&
               a < 2 && b <= 2047 && c <= 2047) {
      uint64_t unwritten;
      std::vector<uint8_t> rgb = dev.frame(unsigned(a), unsigned(b), unsigned(c), unwritten);
      std::printf("ok %zu %" PRIu64 "\n", rgb.size(), unwritten);
      std::fwrite(rgb.data(), 1, rgb.size(), stdout);
    } else if (cmd == "untouched" && n == 4 && parse_u64(argv_[1], a) && parse_u64(argv_[2], b) &&
               parse_u64(argv_[3], c) && a < 2 && b <= 2047 && c <= 2047) {
      std::printf("ok %d\n", dev.untouched(unsigned(a), unsigned(b), unsigned(c)) ? 1 : 0);
    } else if (cmd == "run" && n == 2 && parse_u64(argv_[1], a)) {
      dev.run(a);
      std::printf("ok\n");
    } else if (cmd == "stats" && n == 1) {
      std::printf("ok %s\n", dev.stats().c_str());
    } else if (cmd == "info" && n == 1) {
      std::printf("ok %s\n", dev.info().c_str());
    } else if (cmd == "state" && n == 1) {
      std::printf("ok %s\n", dev.state().c_str());
    } else {
      std::printf("err bad command: %s\n", cmd.c_str());
    }
    std::fflush(stdout);
  }
  return 0;
}
