# SPDX-License-Identifier: GPL-2.0
# Out-of-tree build of fxray.ko.
#   make KDIR=<kernel build dir>                      native (e.g. on the board: /lib/modules/$(uname -r)/build)
#   make KDIR=<dir> CROSS_COMPILE=arm-linux-gnueabihf-  cross, e.g. against Debian's unpacked armmp headers
#   POKE=1 also builds qemu/fxray_poke.ko (TEST ONLY: the QEMU test's stand-in for the hardware)
# `sw/dev setup-linux` unpacks Debian's headers; sw/tests/test_linux_module.py runs this cross build.
KDIR ?= /lib/modules/$(shell uname -r)/build
ARCH ?= arm
MDIR := $(abspath $(dir $(lastword $(MAKEFILE_LIST))))

all:
	$(MAKE) -C $(KDIR) ARCH=$(ARCH) CROSS_COMPILE=$(CROSS_COMPILE) M=$(MDIR) $(if $(POKE),CONFIG_FXRAY_POKE=m) modules

clean:
	$(MAKE) -C $(KDIR) ARCH=$(ARCH) M=$(MDIR) clean

.PHONY: all clean
