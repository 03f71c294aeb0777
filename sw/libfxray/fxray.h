/* SPDX-License-Identifier: Apache-2.0 */
/*
 * libfxray: user-space access to the fxray accelerator through a backend.
 *
 * Every call returns 0 or a negative errno. fxray_submit checks the scene words (fxray_check.h, the same code
 * as the kernel module) before the backend sees them, so a refused scene never reaches any register.
 *
 * Backends: "kernel" (fxray_open: /dev/raytracer, ioctl + read-only mmap) is built in. Another backend (the
 * simulated device of issue 13, a test double) fills a struct fxray_backend and calls fxray_open_backend.
 * The fxray.fixed model device lives in the Python binding (fxray.dev.ModelDevice), not here.
 */
#ifndef LIBFXRAY_H
#define LIBFXRAY_H

#include <stddef.h>
#include <stdint.h>

#include "fxray_uapi.h"

#ifdef __cplusplus
extern "C" {
#endif

struct fxray_backend {
	const char *name;
	int (*info)(void *ctx, struct fxray_info *out);
	/*
	 * words already checked. The driver's semantics: with nothing in flight the frame starts; with one in
	 * flight (rendering) it is kept pending and starts at that frame's DONE; with two
	 * (FXRAY_IN_FLIGHT_MAX) -EBUSY and nothing written
	 */
	int (*submit)(void *ctx, const uint32_t *words, uint64_t *seq);
	/* -ETIMEDOUT, -EINVAL (seq 0 or not submitted), -EINTR, -ENOENT (not one of the last two finished) */
	int (*wait)(void *ctx, struct fxray_wait *w);
	const void *(*frame)(void *ctx, unsigned int slot, size_t *len);	/* NULL: errno set */
	void (*close)(void *ctx);
};

typedef struct fxray_dev fxray_dev;

int fxray_open(const char *path, fxray_dev **out);	/* path NULL: "/dev/raytracer" */
int fxray_open_backend(const struct fxray_backend *be, void *ctx, fxray_dev **out);
const char *fxray_backend_name(const fxray_dev *d);
int fxray_info(fxray_dev *d, struct fxray_info *out);
/* key: a struct fxray_info member name ("max_width", "fb_size", "flags", "fb_offset1", ...) */
int fxray_info_get(fxray_dev *d, const char *key, uint64_t *val);
int fxray_submit(fxray_dev *d, const uint32_t *words, uint64_t *seq, int *bad_word);
int fxray_wait(fxray_dev *d, uint64_t seq, uint32_t timeout_ms, uint32_t *slot, uint32_t *cycles,
	       uint32_t *status);
const void *fxray_frame(fxray_dev *d, unsigned int slot, size_t *len);
void fxray_close(fxray_dev *d);

/* The ABI's facts as functions (for bindings that cannot read C headers). */
unsigned int fxray_scene_nwords(void);
int fxray_check_words(const uint32_t *words);	/* -1 accepted, else the index of the first refused word */
uint32_t fxray_stride(uint32_t width);
uint32_t fxray_abi_version(void);

#ifdef __cplusplus
}
#endif
#endif /* LIBFXRAY_H */
