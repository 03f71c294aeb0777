"""fxray.ko on Debian's real armmp kernel under `qemu-system-arm -M virt` (one boot, about 10-15 s).

sw/linux/qemu/guest.py builds the guest: fxray.ko, the test-only fxray_poke.ko (the CSR window is RAM the kernel
does not use; the poke device plays the hardware: ID (map version 2), FRAME_SEQ / FRAME_CYCLES, STATUS.DONE,
read-back) and fxtest, a static armhf program
on libfxray's kernel backend, in a busybox initramfs, plus a device-tree node for the window with an interrupt
nothing raises but fxray_poke (it sets the GIC's pending bit, as the accelerator's line would). The guest's
/init (sw/linux/qemu/init.sh) prints "T <check> ok|FAIL"; every check below must be ok. Among them: SUBMIT of
frame N+1 while N is in flight writes N+1's words and kicks, a third is EBUSY with nothing written; two frames
finished under one DONE (FRAME_SEQ + 2) both complete, the earlier without cycles, each in its slot. Not covered here: the accelerator itself (QEMU has no model of it: the interrupt is raised by hand), real
DMA into the buffers, the board's bridges.
"""

from __future__ import annotations

import re

import pytest

from test_linux_module import load_guest, setup_linux

CHECKS = [
    # init.sh: probe and unload
    "poke_loaded", "probe_refuses_bad_id", "probe_refuses_v1_id", "insmod", "probe_bound", "irq_requested", "fxtest_exit",
    "dmesg_polling_switch", "unload", "unload_node_gone", "probe_cma_used", "reload_cycles", "unload_no_leak",
    "no_oops",
    # fxtest, raw ioctls
    "open", "second_open_ebusy", "info", "probe_regs", "lseek_espipe", "ioctl_bad_nr", "ioctl_bad_size", "ioctl_bad_dir",
    "ioctl_null_efault", "submit_bad_ptr_efault", "wait_seq0_einval", "wait_unsubmitted_einval", "mmap_ro",
    "mprotect_write_refused", "mmap_write_refused", "mmap_private_write_refused", "mmap_beyond_einval",
    "mmap_too_long_einval", "kernel_rejects_bad_words", "bad_words_no_register_write", "submit",
    "submit_wrote_words_and_kick", "submit_pending", "submit_pending_wrote_words_and_kick", "submit_third_ebusy",
    "submit_third_no_write", "info_in_flight",
    # fxtest, through libfxray
    "lib_open", "lib_info", "wait_timeout", "wait_nonblocking", "wait_timeout_too_long_einval",
    "wait_interruptible", "wait_done_irq", "info_irq_flag", "pending_still_in_flight", "lib_submit",
    "lib_submit_third_ebusy", "irq_without_done_ignored", "wait_done_polled", "wait_merged_first_no_cycles",
    "wait_merged_last", "info_polling_flag", "wait_again_same_record", "lib_rejects_bad_word",
    "lib_bad_word_not_submitted", "lib_submit_polling_mode", "lib_wait_polling_mode", "wait_seq_skew",
    "wait_previous_record", "wait_old_record_enoent", "lib_frame_map", "lib_frame_bad_slot", "reopen_after_close",
]


@pytest.fixture(scope="module")
def console(tmp_path_factory):
    setup_linux()
    guest = load_guest()
    art = guest.build(tmp_path_factory.mktemp("guest"))
    text, wall = guest.boot(art)
    print(f"\nQEMU guest: {wall:.1f} s wall\n" + "\n".join(ln for ln in text.splitlines() if ln.startswith("I ")))
    return text


def test_guest(console):
    results = dict(re.findall(r"^T (\S+) (ok|FAIL.*)$", console, re.M))
    assert "I done" in console, f"the guest did not finish:\n{console[-4000:]}"
    bad = {k: v for k, v in results.items() if v != "ok"}
    missing = [c for c in CHECKS if c not in results]
    extra = [c for c in results if c not in CHECKS]
    assert not bad and not missing and not extra, f"failed {bad}, missing {missing}, unlisted {extra}\n{console}"
