// SPDX-License-Identifier: Apache-2.0
/* libfxray: the backend-independent API and the kernel backend (/dev/raytracer). See fxray.h. */
#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <unistd.h>

#include "fxray.h"
#include "fxray_check.h"

struct fxray_dev {
	const struct fxray_backend *be;
	void *ctx;
};

/* ---- kernel backend */
struct kdev {
	int fd;
	struct fxray_info info;
	const void *map[2];
};

static int k_info(void *ctx, struct fxray_info *out)
{
	struct kdev *k = ctx;

	if (ioctl(k->fd, FXRAY_IOC_INFO, out) < 0)
		return -errno;
	return 0;
}

static int k_submit(void *ctx, const uint32_t *words, uint64_t *seq)
{
	struct kdev *k = ctx;
	struct fxray_submit s;

	memset(&s, 0, sizeof(s));
	memcpy(s.words, words, sizeof(s.words));
	if (ioctl(k->fd, FXRAY_IOC_SUBMIT, &s) < 0)
		return -errno;
	*seq = s.seq;
	return 0;
}

static int k_wait(void *ctx, struct fxray_wait *w)
{
	struct kdev *k = ctx;

	if (ioctl(k->fd, FXRAY_IOC_WAIT, w) < 0)
		return -errno;
	return 0;
}

static const void *k_frame(void *ctx, unsigned int slot, size_t *len)
{
	struct kdev *k = ctx;
	void *p;

	if (slot > 1) {
		errno = EINVAL;
		return NULL;
	}
	if (!k->map[slot]) {
		p = mmap(NULL, k->info.fb_size, PROT_READ, MAP_SHARED, k->fd, (off_t)k->info.fb_offset[slot]);
		if (p == MAP_FAILED)
			return NULL;
		k->map[slot] = p;
	}
	if (len)
		*len = k->info.fb_size;
	return k->map[slot];
}

static void k_close(void *ctx)
{
	struct kdev *k = ctx;
	unsigned int s;

	for (s = 0; s < 2; s++)
		if (k->map[s])
			munmap((void *)k->map[s], k->info.fb_size);
	close(k->fd);
	free(k);
}

static const struct fxray_backend kernel_backend = {
	.name = "kernel",
	.info = k_info,
	.submit = k_submit,
	.wait = k_wait,
	.frame = k_frame,
	.close = k_close,
};

int fxray_open(const char *path, fxray_dev **out)
{
	struct kdev *k;
	int ret;

	*out = NULL;
	k = calloc(1, sizeof(*k));
	if (!k)
		return -ENOMEM;
	k->fd = open(path ? path : "/dev/" FXRAY_DEVNAME, O_RDWR | O_CLOEXEC);
	if (k->fd < 0) {
		ret = -errno;
		free(k);
		return ret;
	}
	ret = k_info(k, &k->info);
	if (!ret && k->info.abi_version != FXRAY_ABI_VERSION)
		ret = -EPROTO;
	if (!ret)
		ret = fxray_open_backend(&kernel_backend, k, out);
	if (ret)
		k_close(k);
	return ret;
}

/* ---- the API */
int fxray_open_backend(const struct fxray_backend *be, void *ctx, fxray_dev **out)
{
	fxray_dev *d;

	*out = NULL;
	if (!be || !be->info || !be->submit || !be->wait || !be->frame)
		return -EINVAL;
	d = calloc(1, sizeof(*d));
	if (!d)
		return -ENOMEM;
	d->be = be;
	d->ctx = ctx;
	*out = d;
	return 0;
}

const char *fxray_backend_name(const fxray_dev *d)
{
	return d->be->name;
}

int fxray_info(fxray_dev *d, struct fxray_info *out)
{
	return d->be->info(d->ctx, out);
}

int fxray_info_get(fxray_dev *d, const char *key, uint64_t *val)
{
	struct fxray_info in;
	int ret = fxray_info(d, &in);

	if (ret)
		return ret;
#define K(name, expr) do { if (!strcmp(key, name)) { *val = (expr); return 0; } } while (0)
	K("abi_version", in.abi_version);
	K("csr_id", in.csr_id);
	K("max_width", in.max_width);
	K("max_height", in.max_height);
	K("scene_words", in.scene_words);
	K("flags", in.flags);
	K("fb_size", in.fb_size);
	K("fb_offset0", in.fb_offset[0]);
	K("fb_offset1", in.fb_offset[1]);
	K("submitted", in.submitted);
	K("completed", in.completed);
#undef K
	return -ENOENT;
}

int fxray_submit(fxray_dev *d, const uint32_t *words, uint64_t *seq, int *bad_word)
{
	int bad = fxray_scene_bad_word(words);

	if (bad_word)
		*bad_word = bad;
	if (bad >= 0)
		return -EINVAL;
	return d->be->submit(d->ctx, words, seq);
}

int fxray_wait(fxray_dev *d, uint64_t seq, uint32_t timeout_ms, uint32_t *slot, uint32_t *cycles,
	       uint32_t *status)
{
	struct fxray_wait w;
	int ret;

	memset(&w, 0, sizeof(w));
	w.seq = seq;
	w.timeout_ms = timeout_ms;
	ret = d->be->wait(d->ctx, &w);
	if (ret)
		return ret;
	if (slot)
		*slot = w.slot;
	if (cycles)
		*cycles = w.cycles;
	if (status)
		*status = w.status;
	return 0;
}

const void *fxray_frame(fxray_dev *d, unsigned int slot, size_t *len)
{
	return d->be->frame(d->ctx, slot, len);
}

void fxray_close(fxray_dev *d)
{
	if (!d)
		return;
	if (d->be->close)
		d->be->close(d->ctx);
	free(d);
}

unsigned int fxray_scene_nwords(void)
{
	return FXRAY_SCENE_NWORDS;
}

int fxray_check_words(const uint32_t *words)
{
	return fxray_scene_bad_word(words);
}

uint32_t fxray_stride(uint32_t width)
{
	return FXRAY_STRIDE(width);
}

uint32_t fxray_abi_version(void)
{
	return FXRAY_ABI_VERSION;
}
