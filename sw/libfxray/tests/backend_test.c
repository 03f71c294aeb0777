// SPDX-License-Identifier: Apache-2.0
/*
 * libfxray's backend interface with a recording test backend (sw/tests/test_libfxray.py builds and runs it):
 * a refused scene never reaches the backend's submit, an accepted one reaches it unchanged, and wait/frame/info
 * pass through, the backend's errors too (a third frame in flight: -EBUSY). The words come from argv (hex, fxray.scene.encode_csr's order), so no scene is typed here.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fxray.h"

struct rec {
	int submits, waits, closes, done;	/* done: frames the test lets finish */
	uint32_t last[FXRAY_SCENE_NWORDS];
	uint32_t fb[16];
};

static int r_info(void *ctx, struct fxray_info *out)
{
	(void)ctx;
	memset(out, 0, sizeof(*out));
	out->abi_version = FXRAY_ABI_VERSION;
	out->max_width = FXRAY_MAX_W;
	return 0;
}

static int r_submit(void *ctx, const uint32_t *words, uint64_t *seq)
{
	struct rec *r = ctx;

	if (r->submits - r->done >= (int)FXRAY_IN_FLIGHT_MAX)
		return -EBUSY;	/* one rendering, one pending */
	memcpy(r->last, words, sizeof(r->last));
	*seq = (uint64_t)++r->submits;
	return 0;
}

static int r_wait(void *ctx, struct fxray_wait *w)
{
	struct rec *r = ctx;

	r->waits++;
	if (w->seq == 0 || w->seq > (uint64_t)r->submits)
		return -EINVAL;
	w->slot = (uint32_t)((w->seq - 1) & 1);
	w->status = FXRAY_WAIT_NO_CYCLES;
	return 0;
}

static const void *r_frame(void *ctx, unsigned int slot, size_t *len)
{
	struct rec *r = ctx;

	if (slot > 1) {
		errno = EINVAL;
		return NULL;
	}
	*len = sizeof(r->fb);
	return r->fb;
}

static void r_close(void *ctx)
{
	((struct rec *)ctx)->closes++;
}

static const struct fxray_backend rec_backend = {
	.name = "record", .info = r_info, .submit = r_submit, .wait = r_wait, .frame = r_frame, .close = r_close,
};

#define CHECK(c) do { if (!(c)) { printf("FAIL line %d: %s\n", __LINE__, #c); return 1; } } while (0)

int main(int argc, char **argv)
{
	uint32_t good[FXRAY_SCENE_NWORDS], bad[FXRAY_SCENE_NWORDS];
	struct rec r;
	fxray_dev *d;
	uint64_t seq = 0, v = 0;
	uint32_t slot = 9, status = 0;
	size_t len = 0;
	unsigned int i;
	int b = 0;

	CHECK(argc == 1 + FXRAY_SCENE_NWORDS);
	for (i = 0; i < FXRAY_SCENE_NWORDS; i++)
		good[i] = (uint32_t)strtoul(argv[1 + i], NULL, 16);
	memset(&r, 0, sizeof(r));
	CHECK(fxray_open_backend(NULL, &r, &d) == -EINVAL);
	CHECK(fxray_open_backend(&rec_backend, &r, &d) == 0);
	CHECK(!strcmp(fxray_backend_name(d), "record"));
	CHECK(fxray_info_get(d, "max_width", &v) == 0 && v == FXRAY_MAX_W);
	CHECK(fxray_info_get(d, "no_such_key", &v) == -ENOENT);

	memcpy(bad, good, sizeof(bad));
	bad[FXRAY_W_SCOL0] = 0x01000000u;	/* above the 24-bit colour */
	CHECK(fxray_submit(d, bad, &seq, &b) == -EINVAL && b == FXRAY_W_SCOL0 && r.submits == 0);
	memcpy(bad, good, sizeof(bad));
	bad[FXRAY_W_RES_H] = bad[FXRAY_W_RES_H] + 3;	/* not 4:3 */
	CHECK(fxray_submit(d, bad, &seq, &b) == -EINVAL && r.submits == 0);
	CHECK(fxray_submit(d, good, &seq, &b) == 0 && b == -1 && seq == 1 && r.submits == 1);
	CHECK(!memcmp(r.last, good, sizeof(good)));
	CHECK(fxray_wait(d, 1, 10, &slot, NULL, &status) == 0 && slot == 0 && status == FXRAY_WAIT_NO_CYCLES);
	CHECK(fxray_wait(d, 2, 10, NULL, NULL, NULL) == -EINVAL);
	CHECK(fxray_submit(d, good, &seq, &b) == 0 && seq == 2);	/* pending behind frame 1 */
	CHECK(fxray_submit(d, good, &seq, &b) == -EBUSY && seq == 2 && r.submits == 2);
	r.done = 1;
	CHECK(fxray_submit(d, good, &seq, &b) == 0 && seq == 3);
	CHECK(fxray_frame(d, 1, &len) == r.fb && len == sizeof(r.fb));
	CHECK(fxray_frame(d, 2, &len) == NULL && errno == EINVAL);
	fxray_close(d);
	CHECK(r.closes == 1);
	printf("backend ok\n");
	return 0;
}
