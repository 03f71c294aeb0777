// SPDX-License-Identifier: GPL-2.0
/*
 * fxray: the Linux driver of the fxray ray-tracing accelerator (fxray:sys:raytracer), /dev/raytracer.
 *
 * A platform driver bound by the device-tree compatible "fxray,raytracer-0.1" (reg: the CSR window,
 * interrupts: the level irq = STATUS.DONE & IRQ_EN.DONE). The ABI is sw/include/fxray_uapi.h, generated
 * from the register map: INFO, SUBMIT (scene words checked, written, kicked; a sequence number back), WAIT
 * (sequence + timeout in; slot, cycles, status out) and a read-only mmap of the two frame buffers. User
 * space never sees the register window or a physical address: only this driver writes FB_BASE0/1 and
 * DMA_CTRL, with buffers it owns (dma_alloc_coherent).
 *
 * One pending frame (register map version 2): the accelerator copies the scene words at a frame's start and
 * keeps one pending kick, so SUBMIT while frame N renders writes frame N+1's words and kicks at once (the
 * hardware starts N+1 at N's DONE, in the other slot). Two frames in flight (one rendering, one pending) is
 * the limit: a third SUBMIT is EBUSY (it does not block; WAIT for the oldest, then submit again).
 *
 * Completion: STATUS.DONE (the interrupt, or polling) says "frames finished"; FRAME_SEQ says how many. The
 * sticky DONE can merge two completions (a late interrupt, a poll period longer than a frame): the driver
 * finishes FRAME_SEQ - (its last count) frames at once. The slot of the v-th frame since reset is (v - 1) & 1
 * (slot 0 first, each finished frame toggles it, FRAME_SEQ counts exactly those), so every frame of a merge
 * gets its slot without the one-deep STATUS.SLOT. WAIT's cycles are FRAME_CYCLES for the last frame of a
 * completion; an earlier frame of a merge reports 0 with FXRAY_WAIT_NO_CYCLES. FRAME_SEQ advancing by more
 * frames than the driver had in flight is FXRAY_WAIT_SEQ_SKEW. Sequence numbers are the driver's own count.
 *
 * No interrupt within irq_bound_ms of a frame's kick (or of the last completion the interrupt delivered)
 * starts polling STATUS (a misrouted or missing interrupt makes a slower driver, not a hang). DONE seen by two
 * polls in a row with no interrupt in between switches the driver to polling for good (FXRAY_INFO_POLLING).
 */

#include <linux/bitops.h>
#include <linux/delay.h>
#include <linux/dma-mapping.h>
#include <linux/fs.h>
#include <linux/interrupt.h>
#include <linux/io.h>
#include <linux/iopoll.h>
#include <linux/jiffies.h>
#include <linux/miscdevice.h>
#include <linux/mm.h>
#include <linux/module.h>
#include <linux/mutex.h>
#include <linux/of.h>
#include <linux/platform_device.h>
#include <linux/slab.h>
#include <linux/spinlock.h>
#include <linux/uaccess.h>
#include <linux/version.h>
#include <linux/wait.h>
#include <linux/workqueue.h>

#include "fxray_uapi.h"
#include "fxray_check.h"

static unsigned int irq_bound_ms = 250;
module_param(irq_bound_ms, uint, 0444);
MODULE_PARM_DESC(irq_bound_ms, "poll STATUS when no interrupt came this long after a kick (ms)");

static unsigned int poll_ms = 2;
module_param(poll_ms, uint, 0444);
MODULE_PARM_DESC(poll_ms, "STATUS poll period once polling (ms)");

struct fxray_rec {
	u64 seq;
	u32 slot;
	u32 cycles;
	u32 status;
};

struct fxray_dev {
	struct device *dev;
	void __iomem *csr;
	int irq;
	u32 id;
	struct miscdevice misc;
	void *fb_cpu[2];
	dma_addr_t fb_dma[2];
	size_t fb_size;
	unsigned long open;	/* bit 0: opened */
	struct mutex submit_lock;	/* one SUBMIT at a time (threads sharing the fd) */
	spinlock_t lock;	/* the state below and the DONE read-clear sequence */
	u64 submitted;	/* frames submitted - completed are in flight: 0, 1 or 2 */
	u64 completed;
	bool irq_seen;
	bool polling;
	bool poll_saw_done;
	u32 hw_seq;	/* FRAME_SEQ when frame `completed` finished (at probe: the accelerator's count) */
	struct fxray_rec last[2];	/* the last two finished frames, by seq & 1 */
	wait_queue_head_t wq;
	struct delayed_work poll_work;
};

/* A module parameter in ms as a delay of at least one jiffy (0 must not make the poll spin). */
static unsigned long fx_delay(unsigned int ms)
{
	return max(1UL, msecs_to_jiffies(ms));
}

static inline u32 fx_rd(struct fxray_dev *fx, u32 off)
{
	return readl(fx->csr + off);
}

static inline void fx_wr(struct fxray_dev *fx, u32 off, u32 val)
{
	writel(val, fx->csr + off);
}

/* Clear a sticky W1C bit only if it is set (a read has no side effect; a write of 1 clears). */
static void fx_w1c_if_set(struct fxray_dev *fx, u32 off, u32 bit)
{
	if (fx_rd(fx, off) & bit)
		fx_wr(fx, off, bit);
}

static inline u32 fxray_in_flight(const struct fxray_dev *fx)
{
	return (u32)(fx->submitted - fx->completed);
}

/*
 * FRAME_SEQ and the FRAME_CYCLES of the frame that made it so: both change at the same edge, so a FRAME_SEQ
 * read on each side of the FRAME_CYCLES read that agree pin the count to it. False if a frame kept finishing
 * in between (the cycles are then unknown).
 */
static bool fxray_read_seq(struct fxray_dev *fx, u32 *seq, u32 *cycles)
{
	unsigned int tries;
	u32 s2;

	*seq = fx_rd(fx, FXRAY_REG_FRAME_SEQ);
	for (tries = 0; tries < 3; tries++) {
		*cycles = fx_rd(fx, FXRAY_REG_FRAME_CYCLES);
		s2 = fx_rd(fx, FXRAY_REG_FRAME_SEQ);
		if (s2 == *seq)
			return true;
		*seq = s2;
	}
	return false;
}

/*
 * With fx->lock held: if STATUS.DONE is set, clear it and finish every frame FRAME_SEQ counts since the last
 * completion (0, 1 or 2 of ours: the sticky DONE merges completions that come close). True if DONE was set.
 * DONE is cleared before FRAME_SEQ is read, so a frame finishing meanwhile either is counted now or sets DONE
 * again; a DONE that finds no new frame (one counted at the previous completion) is only cleared.
 */
static bool fxray_finish_locked(struct fxray_dev *fx, bool polled)
{
	u32 st = fx_rd(fx, FXRAY_REG_STATUS);
	u32 hw, cycles, n, status, i;
	bool cyc_ok;

	if (!(st & FXRAY_STATUS_DONE))
		return false;
	fx_wr(fx, FXRAY_REG_STATUS, FXRAY_STATUS_DONE);
	cyc_ok = fxray_read_seq(fx, &hw, &cycles);
	n = hw - fx->hw_seq;	/* frames finished since the last completion, modulo 2^32 */
	if (!n)
		return true;
	status = polled ? FXRAY_WAIT_POLLED : 0;
	if (fx_rd(fx, FXRAY_REG_DMA_STATUS) & FXRAY_DMA_STATUS_ERR) {
		fx_wr(fx, FXRAY_REG_DMA_STATUS, FXRAY_DMA_STATUS_ERR);
		status |= FXRAY_WAIT_DMA_ERR;	/* since the last completion: this frame or the next one */
	}
	if (n > fxray_in_flight(fx)) {
		/* frames the driver did not kick, or a reset of the accelerator: FRAME_SEQ no longer maps to ours */
		dev_warn_ratelimited(fx->dev, "FRAME_SEQ advanced by %u with %u frames in flight\n", n,
				     fxray_in_flight(fx));
		status |= FXRAY_WAIT_SEQ_SKEW;
		n = fxray_in_flight(fx);
	}
	fx->hw_seq = hw;
	for (i = 0; i < n; i++) {
		struct fxray_rec *r = &fx->last[(fx->completed + 1) & 1];
		bool latest = i + 1 == n;
		u32 v = hw - (n - 1 - i);	/* the FRAME_SEQ value this frame made */

		r->seq = fx->completed + 1;
		r->slot = (v - 1) & 1;	/* slot 0 first after reset, toggled by every finished frame */
		r->cycles = latest && cyc_ok ? cycles : 0;
		r->status = status | (latest && cyc_ok ? 0 : FXRAY_WAIT_NO_CYCLES);
		fx->completed++;
	}
	if (n)
		wake_up_interruptible(&fx->wq);
	return true;
}

static irqreturn_t fxray_irq(int irq, void *data)
{
	struct fxray_dev *fx = data;
	bool done, more;
	u64 before;

	spin_lock(&fx->lock);
	before = fx->completed;
	done = fxray_finish_locked(fx, false);
	if (done) {
		fx->irq_seen = true;
		fx->poll_saw_done = false;
	}
	more = fx->completed != before && fxray_in_flight(fx) && !fx->polling;
	spin_unlock(&fx->lock);
	/* the interrupt works: the frame now rendering gets its own irq_bound_ms before polling starts */
	if (more)
		mod_delayed_work(system_wq, &fx->poll_work, fx_delay(irq_bound_ms));
	return done ? IRQ_HANDLED : IRQ_NONE;
}

static void fxray_poll(struct work_struct *work)
{
	struct fxray_dev *fx = container_of(to_delayed_work(work), struct fxray_dev, poll_work);
	unsigned long flags;
	bool again = false;
	bool switched = false;

	spin_lock_irqsave(&fx->lock, flags);
	if (fxray_in_flight(fx)) {
		if (fx->polling || fx->poll_saw_done) {
			if (fxray_finish_locked(fx, true) && !fx->polling) {
				fx->polling = true;
				switched = true;
			}
		} else if (fx_rd(fx, FXRAY_REG_STATUS) & FXRAY_STATUS_DONE) {
			/* The interrupt handler gets one more poll period before DONE counts as missed. */
			fx->poll_saw_done = true;
		}
		again = fxray_in_flight(fx) != 0;
	}
	spin_unlock_irqrestore(&fx->lock, flags);
	if (switched)
		dev_warn(fx->dev, "frame done but no interrupt within %u ms: polling STATUS from now on\n",
			 irq_bound_ms);
	if (again)
		schedule_delayed_work(&fx->poll_work, fx_delay(poll_ms));
}

static long fxray_ioc_info(struct fxray_dev *fx, void __user *arg)
{
	struct fxray_info in;
	unsigned long flags;

	memset(&in, 0, sizeof(in));
	in.abi_version = FXRAY_ABI_VERSION;
	in.csr_id = fx->id;
	in.max_width = FXRAY_MAX_W;
	in.max_height = FXRAY_MAX_H;
	in.scene_words = FXRAY_SCENE_NWORDS;
	in.fb_size = fx->fb_size;
	in.fb_offset[0] = 0;
	in.fb_offset[1] = fx->fb_size;
	spin_lock_irqsave(&fx->lock, flags);
	in.flags = (fx->irq_seen ? FXRAY_INFO_IRQ : 0) | (fx->polling ? FXRAY_INFO_POLLING : 0) |
		   FXRAY_INFO_HW_CYCLES | FXRAY_INFO_PENDING;
	in.submitted = fx->submitted;
	in.completed = fx->completed;
	spin_unlock_irqrestore(&fx->lock, flags);
	return copy_to_user(arg, &in, sizeof(in)) ? -EFAULT : 0;
}

/*
 * Nothing in flight: write the words and kick (the frame starts). One in flight: the same (the accelerator has
 * copied the rendering frame's words and keeps this kick pending; the frame starts at that frame's DONE). Two:
 * EBUSY, nothing written.
 */
static long fxray_ioc_submit(struct fxray_dev *fx, void __user *arg)
{
	struct fxray_submit s;
	unsigned long flags;
	unsigned int i;
	u32 n;
	int bad;
	long ret = 0;

	if (copy_from_user(&s, arg, sizeof(s)))
		return -EFAULT;
	if (s.flags)
		return -EINVAL;
	bad = fxray_scene_bad_word(s.words);
	if (bad >= 0) {
		s.bad_word = bad;
		s.seq = 0;
		return copy_to_user(arg, &s, sizeof(s)) ? -EFAULT : -EINVAL;
	}
	mutex_lock(&fx->submit_lock);	/* only SUBMIT adds frames: in flight can only drop until the kick */
	spin_lock_irqsave(&fx->lock, flags);
	n = fxray_in_flight(fx);
	spin_unlock_irqrestore(&fx->lock, flags);
	if (n >= FXRAY_IN_FLIGHT_MAX)
		ret = -EBUSY;
	else if (!n && (fx_rd(fx, FXRAY_REG_STATUS) & FXRAY_STATUS_BUSY))
		ret = -EBUSY;	/* the accelerator renders a frame that is not ours */
	if (ret)
		goto out;
	for (i = 0; i < FXRAY_SCENE_NWORDS; i++)
		fx_wr(fx, fxray_word_rules[i].off, s.words[i]);
	spin_lock_irqsave(&fx->lock, flags);
	n = fxray_in_flight(fx);
	if (!n) {
		/* idle: a stale DONE (of a frame already counted) or ERR must not be taken for this frame's */
		fx_w1c_if_set(fx, FXRAY_REG_STATUS, FXRAY_STATUS_DONE);
		fx_w1c_if_set(fx, FXRAY_REG_DMA_STATUS, FXRAY_DMA_STATUS_ERR);
		fx->poll_saw_done = false;
	}
	fx->submitted++;
	s.seq = fx->submitted;
	s.bad_word = 0;
	fx_wr(fx, FXRAY_REG_CONTROL, FXRAY_CONTROL_KICK);
	spin_unlock_irqrestore(&fx->lock, flags);
	/*
	 * The first frame in flight (re)arms the poll: the interrupt's bound, or the poll period once polling. A
	 * pending frame leaves it as it is: armed for the frame rendering.
	 */
	if (!n)
		mod_delayed_work(system_wq, &fx->poll_work, fx_delay(fx->polling ? poll_ms : irq_bound_ms));
	if (copy_to_user(arg, &s, sizeof(s)))
		ret = -EFAULT;	/* the frame was submitted; INFO.submitted gives its number */
out:
	mutex_unlock(&fx->submit_lock);
	return ret;
}

static bool fxray_reached(struct fxray_dev *fx, u64 seq)
{
	unsigned long flags;
	bool r;

	spin_lock_irqsave(&fx->lock, flags);
	r = fx->completed >= seq;
	spin_unlock_irqrestore(&fx->lock, flags);
	return r;
}

static long fxray_ioc_wait(struct fxray_dev *fx, void __user *arg)
{
	struct fxray_wait w;
	struct fxray_rec r;
	unsigned long flags;
	u64 submitted;
	long t;

	if (copy_from_user(&w, arg, sizeof(w)))
		return -EFAULT;
	if (w.timeout_ms > FXRAY_WAIT_MAX_MS)
		return -EINVAL;
	spin_lock_irqsave(&fx->lock, flags);
	submitted = fx->submitted;
	spin_unlock_irqrestore(&fx->lock, flags);
	if (w.seq == 0 || w.seq > submitted)
		return -EINVAL;
	if (!fxray_reached(fx, w.seq)) {
		if (!w.timeout_ms)
			return -ETIMEDOUT;
		t = wait_event_interruptible_timeout(fx->wq, fxray_reached(fx, w.seq),
						     msecs_to_jiffies(w.timeout_ms));
		if (t < 0)
			return t;	/* -ERESTARTSYS: a signal */
		if (t == 0)
			return -ETIMEDOUT;
	}
	spin_lock_irqsave(&fx->lock, flags);
	r = fx->last[w.seq & 1];
	spin_unlock_irqrestore(&fx->lock, flags);
	if (r.seq != w.seq)
		return -ENOENT;	/* finished long ago: only the last two frames are kept */
	w.slot = r.slot;
	w.cycles = r.cycles;
	w.status = r.status;
	return copy_to_user(arg, &w, sizeof(w)) ? -EFAULT : 0;
}

static struct fxray_dev *fx_of_file(struct file *f)
{
	return container_of(f->private_data, struct fxray_dev, misc);
}

static long fxray_ioctl(struct file *f, unsigned int cmd, unsigned long arg)
{
	struct fxray_dev *fx = fx_of_file(f);
	void __user *p = (void __user *)arg;

	switch (cmd) {
	case FXRAY_IOC_INFO:
		return fxray_ioc_info(fx, p);
	case FXRAY_IOC_SUBMIT:
		return fxray_ioc_submit(fx, p);
	case FXRAY_IOC_WAIT:
		return fxray_ioc_wait(fx, p);
	default:
		return -ENOTTY;	/* also a known number with the wrong size or direction */
	}
}

static int fxray_mmap(struct file *f, struct vm_area_struct *vma)
{
	struct fxray_dev *fx = fx_of_file(f);
	unsigned long len = vma->vm_end - vma->vm_start;
	u64 off = (u64)vma->vm_pgoff << PAGE_SHIFT;
	unsigned int s;

	if (vma->vm_flags & VM_WRITE)
		return -EPERM;	/* frame buffers are read-only for user space */
#if LINUX_VERSION_CODE >= KERNEL_VERSION(6, 3, 0)
	vm_flags_clear(vma, VM_MAYWRITE);
#else
	vma->vm_flags &= ~VM_MAYWRITE;	/* and mprotect cannot make them writable */
#endif
	for (s = 0; s < 2; s++) {
		u64 base = (u64)s * fx->fb_size;

		if (off < base || off >= base + fx->fb_size)
			continue;
		if (len > fx->fb_size - (off - base))
			return -EINVAL;
		vma->vm_pgoff = (off - base) >> PAGE_SHIFT;
		return dma_mmap_coherent(fx->dev, vma, fx->fb_cpu[s], fx->fb_dma[s], fx->fb_size);
	}
	return -EINVAL;	/* nothing else can be mapped: the register window never */
}

static int fxray_open(struct inode *inode, struct file *f)
{
	struct fxray_dev *fx = fx_of_file(f);

	if (test_and_set_bit(0, &fx->open))
		return -EBUSY;
	return nonseekable_open(inode, f);
}

static int fxray_release(struct inode *inode, struct file *f)
{
	struct fxray_dev *fx = fx_of_file(f);

	clear_bit(0, &fx->open);
	return 0;
}

static const struct file_operations fxray_fops = {
	.owner = THIS_MODULE,
	.open = fxray_open,
	.release = fxray_release,
	.unlocked_ioctl = fxray_ioctl,
	.compat_ioctl = compat_ptr_ioctl,
	.mmap = fxray_mmap,	/* no llseek: nonseekable_open makes lseek ESPIPE */
};

static void fxray_free_fbs(struct fxray_dev *fx)
{
	unsigned int s;

	for (s = 0; s < 2; s++)
		if (fx->fb_cpu[s])
			dma_free_coherent(fx->dev, fx->fb_size, fx->fb_cpu[s], fx->fb_dma[s]);
}

/* Stop the accelerator; true once it is idle (no frame, no DMA), so its buffers may be freed. */
static bool fxray_quiesce(struct fxray_dev *fx)
{
	u32 st, ds;
	int ret;

	fx_wr(fx, FXRAY_REG_IRQ_EN, 0);
	fx_wr(fx, FXRAY_REG_CONTROL, FXRAY_CONTROL_CLEAR);
	ret = readl_poll_timeout(fx->csr + FXRAY_REG_STATUS, st, !(st & FXRAY_STATUS_BUSY), 100, 200000);
	if (!ret)
		ret = readl_poll_timeout(fx->csr + FXRAY_REG_DMA_STATUS, ds, !(ds & FXRAY_DMA_STATUS_BUSY),
					 100, 200000);
	fx_wr(fx, FXRAY_REG_DMA_CTRL, 0);
	return ret == 0;
}

static int fxray_probe(struct platform_device *pdev)
{
	struct device *dev = &pdev->dev;
	struct fxray_dev *fx;
	struct resource *res;
	unsigned int s;
	int ret;

	fx = devm_kzalloc(dev, sizeof(*fx), GFP_KERNEL);
	if (!fx)
		return -ENOMEM;
	fx->dev = dev;
	mutex_init(&fx->submit_lock);
	spin_lock_init(&fx->lock);
	init_waitqueue_head(&fx->wq);
	INIT_DELAYED_WORK(&fx->poll_work, fxray_poll);

	fx->csr = devm_platform_get_and_ioremap_resource(pdev, 0, &res);
	if (IS_ERR(fx->csr))
		return PTR_ERR(fx->csr);
	if (resource_size(res) < FXRAY_CSR_SPAN) {
		dev_err(dev, "CSR window %pR smaller than the map (0x%x bytes)\n", res, FXRAY_CSR_SPAN);
		return -EINVAL;
	}
	fx->id = fx_rd(fx, FXRAY_REG_ID);
	if (fx->id != FXRAY_CSR_ID_WORD) {
		dev_err(dev, "ID 0x%08x: expected 0x%08x (magic 0x%04x, map version %u)\n", fx->id,
			FXRAY_CSR_ID_WORD, FXRAY_CSR_MAGIC, FXRAY_CSR_VERSION);
		return -ENODEV;
	}
	fx->irq = platform_get_irq_optional(pdev, 0);
	if (fx->irq == -EPROBE_DEFER)
		return fx->irq;

	ret = dma_set_mask_and_coherent(dev, DMA_BIT_MASK(32));	/* FB_BASE is 32 bits */
	if (ret)
		return ret;
	fx->fb_size = PAGE_ALIGN(FXRAY_FRAME_BYTES(FXRAY_MAX_W, FXRAY_MAX_H));
	for (s = 0; s < 2; s++) {
		fx->fb_cpu[s] = dma_alloc_coherent(dev, fx->fb_size, &fx->fb_dma[s], GFP_KERNEL);
		if (!fx->fb_cpu[s]) {
			ret = -ENOMEM;
			goto err_fb;
		}
		if (fx->fb_dma[s] & ~(dma_addr_t)FXRAY_FB_BASE0_ADDR) {	/* 8-byte aligned, below 4 GiB */
			ret = -EINVAL;
			goto err_fb;
		}
	}

	/* The accelerator idle, then aimed at our buffers only. */
	if (!fxray_quiesce(fx)) {
		dev_err(dev, "accelerator does not go idle after CLEAR\n");
		ret = -EIO;
		goto err_fb;
	}
	fx_w1c_if_set(fx, FXRAY_REG_STATUS, FXRAY_STATUS_DONE);
	fx_w1c_if_set(fx, FXRAY_REG_DMA_STATUS, FXRAY_DMA_STATUS_ERR);
	fx_wr(fx, FXRAY_REG_FB_BASE0, lower_32_bits(fx->fb_dma[0]));
	fx_wr(fx, FXRAY_REG_FB_BASE1, lower_32_bits(fx->fb_dma[1]));
	fx_wr(fx, FXRAY_REG_DMA_CTRL, FXRAY_DMA_CTRL_ENABLE);
	fx->hw_seq = fx_rd(fx, FXRAY_REG_FRAME_SEQ);	/* frames before ours (CLEAR abandons: not counted) */

	if (fx->irq > 0) {
		ret = request_irq(fx->irq, fxray_irq, 0, dev_name(dev), fx);
		if (ret) {
			dev_err(dev, "irq %d: %d\n", fx->irq, ret);
			goto err_hw;
		}
		fx_wr(fx, FXRAY_REG_IRQ_EN, FXRAY_IRQ_EN_DONE);
	} else {
		fx->polling = true;
		dev_warn(dev, "no interrupt in the device tree: polling STATUS\n");
	}

	fx->misc.minor = MISC_DYNAMIC_MINOR;
	fx->misc.name = FXRAY_DEVNAME;
	fx->misc.fops = &fxray_fops;
	fx->misc.parent = dev;
	ret = misc_register(&fx->misc);
	if (ret)
		goto err_irq;
	platform_set_drvdata(pdev, fx);
	dev_info(dev, "fxray id 0x%08x, irq %d, frame buffers %pad %pad (%zu bytes each), /dev/%s\n", fx->id,
		 fx->irq, &fx->fb_dma[0], &fx->fb_dma[1], fx->fb_size, FXRAY_DEVNAME);
	return 0;

err_irq:
	if (fx->irq > 0) {
		fx_wr(fx, FXRAY_REG_IRQ_EN, 0);
		free_irq(fx->irq, fx);
	}
err_hw:
	if (!fxray_quiesce(fx)) {
		dev_err(dev, "accelerator busy: frame buffers leaked on purpose\n");
		return ret;
	}
err_fb:
	fxray_free_fbs(fx);
	return ret;
}

static int fxray_remove(struct platform_device *pdev)
{
	struct fxray_dev *fx = platform_get_drvdata(pdev);
	bool idle;

	misc_deregister(&fx->misc);
	fx_wr(fx, FXRAY_REG_IRQ_EN, 0);
	if (fx->irq > 0)
		free_irq(fx->irq, fx);
	cancel_delayed_work_sync(&fx->poll_work);
	idle = fxray_quiesce(fx);
	if (idle)
		fxray_free_fbs(fx);
	else
		dev_err(fx->dev, "accelerator busy at remove: frame buffers leaked on purpose\n");
	return 0;
}

static const struct of_device_id fxray_of_match[] = {
	{ .compatible = FXRAY_COMPATIBLE },
	{ }
};
/*
 * No MODULE_DEVICE_TABLE(of, ...): Debian's amd64 modpost reads the table with amd64 struct sizes and fails
 * on an armhf module. The aliases it would generate, written out:
 */
MODULE_ALIAS("of:N*T*C" FXRAY_COMPATIBLE);
MODULE_ALIAS("of:N*T*C" FXRAY_COMPATIBLE "C*");

static struct platform_driver fxray_driver = {
	.probe = fxray_probe,
	.remove = fxray_remove,
	.driver = {
		.name = "fxray",
		.of_match_table = fxray_of_match,
		.suppress_bind_attrs = true,	/* no unbind while a file is open */
	},
};
module_platform_driver(fxray_driver);

MODULE_DESCRIPTION("fxray ray-tracing accelerator: /dev/raytracer");
MODULE_AUTHOR("the fxray authors");
MODULE_LICENSE("GPL");
