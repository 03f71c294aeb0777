# SPDX-License-Identifier: Apache-2.0
# libfxray: make [CC=arm-linux-gnueabihf-gcc] [OUT=dir]  ->  OUT/libfxray.a, OUT/libfxray.so
CC ?= cc
OUT ?= .
SRC := $(abspath $(dir $(lastword $(MAKEFILE_LIST))))
CFLAGS ?= -O2
CFLAGS += -std=gnu11 -Wall -Wextra -Werror -fPIC -I$(SRC) -I$(SRC)/../linux -I$(SRC)/../include

all: $(OUT)/libfxray.a $(OUT)/libfxray.so

$(OUT)/fxray.o: $(SRC)/fxray.c $(SRC)/fxray.h $(SRC)/../linux/fxray_check.h $(SRC)/../include/fxray_uapi.h
	$(CC) $(CFLAGS) -c -o $@ $<

$(OUT)/libfxray.a: $(OUT)/fxray.o
	$(AR) rcs $@ $^

$(OUT)/libfxray.so: $(OUT)/fxray.o
	$(CC) -shared -o $@ $^

.PHONY: all
