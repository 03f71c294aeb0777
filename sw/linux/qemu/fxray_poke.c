// SPDX-License-Identifier: GPL-2.0
/*
 * fxray_poke: TEST ONLY (the QEMU test, sw/tests/test_linux_qemu.py). In QEMU the fxray CSR window is plain
 * RAM outside the kernel's memory; this module maps the same window and gives the guest test program
 * /dev/fxray_poke: pread/pwrite of one 32-bit word at a byte offset. It plays the hardware: it sets ID before
 * fxray.ko probes, sets FRAME_CYCLES, FRAME_SEQ and STATUS.DONE to end frames, and reads back what the driver
 * wrote. A write (any value)
 * at offset POKE_IRQ raises the driver's interrupt once: it sets the GIC distributor's pending bit of irq_id
 * (GICD_ISPENDR), as the accelerator's level irq would. Never on a board.
 */
#include <linux/bitops.h>
#include <linux/fs.h>
#include <linux/io.h>
#include <linux/miscdevice.h>
#include <linux/module.h>
#include <linux/uaccess.h>

#define POKE_SPAN 0x200
#define POKE_IRQ POKE_SPAN	/* the offset just past the window */
#define GICD_ISPENDR 0x200

static unsigned long gicd;
module_param(gicd, ulong, 0444);
MODULE_PARM_DESC(gicd, "physical address of the GIC distributor (0: no interrupt raising)");

static unsigned int irq_id;
module_param(irq_id, uint, 0444);
MODULE_PARM_DESC(irq_id, "GIC interrupt ID of the driver's interrupt (SPI n = 32 + n)");

static void __iomem *dist;

static unsigned long base;
module_param(base, ulong, 0444);
MODULE_PARM_DESC(base, "physical address of the RAM that stands in for the CSR window");

static void __iomem *win;

static ssize_t poke_rw(char __user *ubuf, const char __user *wbuf, size_t len, loff_t *ppos)
{
	u32 v;

	if (wbuf && *ppos == POKE_IRQ && len == 4) {
		if (!dist || irq_id < 32 || irq_id >= 1020)
			return -ENODEV;
		writel(BIT(irq_id % 32), dist + GICD_ISPENDR + 4 * (irq_id / 32));
		return 4;
	}
	if (len != 4 || *ppos < 0 || *ppos > POKE_SPAN - 4 || (*ppos & 3))
		return -EINVAL;
	if (wbuf) {
		if (copy_from_user(&v, wbuf, 4))
			return -EFAULT;
		writel(v, win + *ppos);
	} else {
		v = readl(win + *ppos);
		if (copy_to_user(ubuf, &v, 4))
			return -EFAULT;
	}
	return 4;
}

static ssize_t poke_read(struct file *f, char __user *buf, size_t len, loff_t *ppos)
{
	return poke_rw(buf, NULL, len, ppos);
}

static ssize_t poke_write(struct file *f, const char __user *buf, size_t len, loff_t *ppos)
{
	return poke_rw(NULL, buf, len, ppos);
}

static const struct file_operations poke_fops = {
	.owner = THIS_MODULE,
	.read = poke_read,
	.write = poke_write,
	.llseek = default_llseek,
};

static struct miscdevice poke_misc = {
	.minor = MISC_DYNAMIC_MINOR,
	.name = "fxray_poke",
	.fops = &poke_fops,
};

static int __init poke_init(void)
{
	int ret;

	if (!base)
		return -EINVAL;
	win = ioremap(base, POKE_SPAN);
	if (!win)
		return -ENOMEM;
	if (gicd) {
		dist = ioremap(gicd, 0x1000);
		if (!dist) {
			iounmap(win);
			return -ENOMEM;
		}
	}
	ret = misc_register(&poke_misc);
	if (ret) {
		if (dist)
			iounmap(dist);
		iounmap(win);
	}
	return ret;
}

static void __exit poke_exit(void)
{
	misc_deregister(&poke_misc);
	if (dist)
		iounmap(dist);
	iounmap(win);
}

module_init(poke_init);
module_exit(poke_exit);
MODULE_DESCRIPTION("fxray QEMU test helper: the CSR window stand-in");
MODULE_LICENSE("GPL");
